"""The compiled closed loop: one CasADi graph of plant, law, reference and disturbance.

- ``graph``: the graph and its functions (right-hand side, torque, law, plant).
- ``cvodes``: continuous mode on SUNDIALS CVODES with the graph's exact Jacobian.
- ``sampled``: sampled mode (law, zero-order hold, plant RK4 substeps) as one compiled loop.
- ``parameters``: the loop's numbers as inputs of its functions, and the key under which runs of
  one structure share them (graph, integrators, native code).
- ``cache``: ``LoopCache``, the loops kept and shared, with its limits (passed in; ``DEFAULT_CACHE``).

CasADi evaluates the graphs in its SX virtual machine: no C compiler is needed.
"""
