"""Questions a real arm's loop raises, answered by runs: the slowest stable control rate and its margin
(``min_rate``), the peak motor torque against the URDF's effort limits (``torque``), and the
``docs/real_loop.md`` generator (``report``)."""
