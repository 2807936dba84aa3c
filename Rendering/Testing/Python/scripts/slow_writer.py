"""An atomic output (sparsegrid._outputs) written far more slowly than any real one: prints WRITING
once the write is under way, FINISHED after a minute (test_render_faults.py signals it mid-write).

    python3 slow_writer.py PATH
"""

import sys
import time
from sparsegrid._outputs import atomic_output, run_main


def main():
    with atomic_output(sys.argv[1]) as temp:
        with open(temp, "wb") as f:
            f.write(b"new" * 1000)
            f.flush()
            print("WRITING", flush=True)
            # A writer much slower than any real one, so that the signal lands inside the write.
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                f.write(b"x" * 4096)
                f.flush()
                time.sleep(0.01)
    print("FINISHED", flush=True)
    return 0


sys.exit(run_main("slow-writer", main))
