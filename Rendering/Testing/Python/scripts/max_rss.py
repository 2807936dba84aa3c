"""Runs a command and prints its peak resident memory to stderr as "MAXRSS_KB n", ending with its
status (test_render_faults.py).

    python3 max_rss.py COMMAND [ARG ...]
"""

import resource
import subprocess
import sys

status = subprocess.run(sys.argv[1:]).returncode
print("MAXRSS_KB", resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr)
sys.exit(status)
