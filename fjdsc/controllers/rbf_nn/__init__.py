"""The RBF neural-network backstepping controller of the paper's ref. [14] (a learning baseline).

- ``controller``: ``RBFNNBackstepping``, the law and its weight adaptation;
- ``basis``: the Gaussian radial basis functions and their centres;
- ``section``: its ``controller`` section; ``build``: the controller from it.
"""
