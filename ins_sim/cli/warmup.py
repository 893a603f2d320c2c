"""``ins-sim warmup``: compile every numerical kernel into numba's cache ahead of time
(app.warmup)."""

EXAMPLES = """examples:
  %(prog)s            # once after installing; make demo runs it once per install
"""


def configure(p):
    """warmup has no options."""


def run(args):
    from ins_sim.app import warmup

    return warmup.run()
