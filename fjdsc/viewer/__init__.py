"""Watching a run: a live meshcat viewer (``fjdsc view``) and an offline HTML animation (``fjdsc export-html``).

The arm is drawn at q(t), a translucent ghost at the reference q_d(t) with
the line its tool frame follows, and at every joint a motor needle (q_m)
against a link needle (q). meshcat is imported only when one of these runs:
``import fjdsc.viewer`` costs nothing.

Modules: ``scene`` (what is drawn, shared), ``live`` (server and playback),
``html`` (the self-contained file), ``trace`` (the reference's path),
``server`` (the loopback-only meshcat server process), ``commands`` (the
CLI subcommands).
"""
