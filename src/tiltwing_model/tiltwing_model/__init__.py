"""Model of the tandem tilt-wing eVTOL, shared by the plant (tiltwing_fdm) and the onboard model of the flight controller (tiltwing_fcs)."""
