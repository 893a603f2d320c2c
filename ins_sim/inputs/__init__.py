"""What a command reads before it computes: a run directory or a bare log resolved into its
files, start point and alignment time, and read with the checks every path to the navigator
shares (run.json's keys, the log's bounds, the truth as the log's own)."""
