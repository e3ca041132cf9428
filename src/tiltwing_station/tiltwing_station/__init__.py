"""Pilot station: the live graph over the Foxglove WebSocket protocol and the browser PFD."""
