"""The compiled closed loop: one CasADi graph of plant, law, reference and disturbance.

- ``graph``: the graph and its functions (right-hand side, torque, law, plant).
- ``cvodes``: continuous mode on SUNDIALS CVODES with the graph's exact Jacobian.
- ``sampled``: sampled mode (law, zero-order hold, plant RK4 substeps) as one compiled loop.

CasADi evaluates the graphs in its SX virtual machine: no C compiler is needed.
"""
