"""Flight control of the tandem tilt-wing: pilot command filters, reference models, hybrid NDI, OSQP control allocation, the onboard model; the command_filter and controller nodes."""
