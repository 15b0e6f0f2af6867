"""Drawing: the top-down view of an episode (`top_down`), the drone's camera panel (`drone_view`) and
the evaluation's tables and figures (`eval_report`). Reads the simulator's state; imports no CLI."""
