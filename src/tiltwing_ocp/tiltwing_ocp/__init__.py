"""Optimal-control study of sec:res:ocp (CasADi + IPOPT); see docs/ocp.md."""
