"""Flight dynamics (the plant) of the tandem tilt-wing eVTOL: 6-DoF rigid body and RK4 over the loads of tiltwing_model, actuator dynamics, ground contact, trim; and the fdm node."""
