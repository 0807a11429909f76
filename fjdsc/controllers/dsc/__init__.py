"""The adaptive dynamic surface control of the paper (section 3, eqs. 9-38).

- ``law``: the law, one line per equation, on numpy, CasADi SX and as C;
- ``controller``: ``AdaptiveDSC``, the law behind ``Controller``, with its state and projection;
- ``section``: its ``controller`` sections (``adaptive_dsc``, ``dsc_known``); ``build``: both built from them;
- ``gains``: ``DSCGains`` (the one declaration of the 14 gains) and ``ThetaHat``; ``schedule``: gains that vary in
  time (Figure 4's);
- ``compiled``: the law as generated C for ``Controller.step``;
- ``known``: the DSC with the true parameters and adaptation off (a baseline);
- ``lyapunov``: the Lyapunov function V(t) of the proof (eqs. 39-44);
- ``tuning``: the gain procedure (``fjdsc gains``, ``gains: {suggest: ...}``).
"""
