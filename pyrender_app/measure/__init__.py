"""The lab: what measures the scan-line engine (pyrender_app/scanline/), never part of it.

counted.py    Counted numbers: floats that record the arithmetic done with them
opcount.py    the operation counter: the engine's own loops and passes run on Counted numbers
looptime.py   the loop timer: controlled pairs of compiled loops, setup + loop per span
mix.py        the compiled instruction mix of a loop (its optimized LLVM IR)
drift.py      float32 drift of the recurrences along a span
point_loops.py  Sections 5-6's experiment loops (one thing each, for the timed pairs)
op_chains.py  one operation's latency and throughput (mul, div, sqrt chains and streams)

claims/ and analysis/ import it; the engine never does (tests/test_structure.py).
"""
