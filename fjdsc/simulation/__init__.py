"""Closed-loop simulation of plant and controller.

- ``simulate``: ``simulate`` and ``SimulationOptions``: continuous co-simulation or the sampled loop, on scipy
  or on the compiled engines of ``compiled``;
- ``result``: ``Result``, what a simulation returns;
- ``interrupts``: Ctrl-C and SIGTERM kept as interrupts through CasADi's calls.
"""
