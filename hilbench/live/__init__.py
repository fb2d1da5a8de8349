"""The live console: watch a run as it happens, act by hand, keep the session as a test case.

    session.py    LiveSession, the simulation's observer (Simulation.observer): takes each
                  logged row's plotted columns, fires the operator's actions at the next
                  control period, pauses and paces a lockstep run
    server.py     the local web server (stdlib http.server, server-sent events), its token
                  and its checks of what the page sends
    recording.py  the session as a scripted test case (--record-case)
    static/       the page: index.html, live.js, live.css and uPlot (vendored, MIT)

The live view reads the run; it never changes it. The same case and seed give the same log
with and without it (tests/live/test_session.py); a manual action is an `at:` event whose
time is the control period it was applied at, so a recorded session replays bit for bit.
"""
