"""``LoopCache``: the compiled loops a process keeps, with its limits, passed to the engines.

A loop's functions are built once per structure (``fjdsc.simulation.compiled.parameters``)
and kept per thread (native code has buffers of its own); what the engines build from them
(CVODES integrators, mapped functions, native code) is kept with them. ``DEFAULT_CACHE`` is the
one ``simulate`` uses unless given another; a test or a user who wants other limits builds one.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any


@dataclass
class LoopCache:
    """The compiled loops of the runs it is passed to, and how they are kept.

    Attributes:
        max_structures: structures whose functions each thread keeps (least recently used dropped first).
        share: whether loops are shared: False bakes every number into each run's own graph (CasADi then
            folds products of constants, e.g. 60 * (2 x) -> 120 x, so continuous runs differ from shared
            ones in the last bits, within the integrator's tolerance; sampled runs are bit-identical either way).
        native_after: from this run of one structure and grid length on, the torque on the output grid is
            native code (built once, kept on disk); a lone run keeps CasADi's virtual machine and needs no C build.
        lapack_threads: threads of the LAPACK that CasADi ships (its own OpenBLAS) while CVODES runs, or None to
            leave them; one, as the Newton matrices are small and dense (24-400 states) and on a loaded 2-core
            machine OpenBLAS's threads made Panda's 4 s run 3x slower (measured).
        unrolled_substeps: most plant substeps per sample a sampled loop writes out in line; more run as a loop
            (the same numbers, bit for bit; 1000 substeps inlined were 2.6 MB of C).
    """

    max_structures: int = 16
    share: bool = True
    native_after: int = 2
    lapack_threads: int | None = 1
    unrolled_substeps: int = 16
    _local: threading.local = field(default_factory=threading.local, init=False, repr=False, compare=False)

    def loops(self) -> OrderedDict[str, list[Any]]:
        """This thread's loops: structure key -> the shared loops of that key, least recently used first."""
        if not hasattr(self._local, "loops"):
            self._local.loops = OrderedDict()
        return self._local.loops

    def clear(self) -> None:
        """Forget this thread's loops (the next run of each structure builds it again)."""
        self.loops().clear()

    def kept(self, store: dict, key: Hashable, build: Callable[[], Any]) -> Any:
        """``store[key]``, built by ``build()`` on first use (``store``: a loop's ``LoopFunctions.cache``)."""
        if key not in store:
            store[key] = build()
        return store[key]


#: The cache ``simulate`` and the engines use when none is passed.
DEFAULT_CACHE = LoopCache()
