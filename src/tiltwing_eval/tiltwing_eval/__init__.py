"""How a run is judged: the envelope oracle of tab:Vars, the settle states after a stick release,
the mission's time series and summary, and the fig:results_sim figure. Plain Python (numpy,
matplotlib); no rclpy, no launching: the commands that run things are in tiltwing_tools."""
