"""Flight dynamics of the tandem tilt-wing eVTOL: 6-DoF rigid body, strip aerodynamics, propellers, tilt wings, elevons, air brake, actuators, ground contact, trim; and the fdm node."""
