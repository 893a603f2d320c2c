"""The application layer: one use case per command of the command line, each a module with a
``run(...)`` that takes typed arguments and returns one outcome.Outcome (the lines to print,
the files written, the exit status), and the workflows behind them (read, compute, render,
write), which the Python front door (ins_sim.api) offers to notebooks as they are.

The modules below this package compute and render; this one decides what a command reads,
in which order it checks, computes and writes, and what it says.
"""
