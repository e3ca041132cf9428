"""How people use tiltwing: launch script, MCAP recorder and replay, topic and bag inspection, plots and the main mission job, behind one tiltwing command."""
