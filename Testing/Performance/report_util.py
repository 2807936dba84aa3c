"""The reports' formatting, shared by the benchmarks' report sections and report.py: numbers, tables,
the line that names a results file's run, and Report, the document a section adds its lines to.

Only the standard library: report.py imports every benchmark for its section, and a benchmark keeps
its heavy imports (sparsegrid, VTK, SciPy, matplotlib) inside the functions that measure.
"""

import json
import os

OTHERS_NOTICEABLE = 0.1  # share of CPU time taken by other processes that makes timings suspect
NOT_MEASURED = "_Not measured yet: run `./sgvis bench`._"


def load(results, name):
    """The results file `name` in the folder `results`, None where it is missing."""
    path = os.path.join(results, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def size(nbytes):
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes:.0f} B"


def sec(seconds):
    if seconds >= 100:
        return f"{seconds:.0f} s"
    if seconds >= 1:
        return f"{seconds:.2f} s"
    return f"{seconds * 1000:.3g} ms"


def num(value, digits=3):
    return f"{value:.{digits}g}" if isinstance(value, float) else str(value)


def err(e):
    """max / RMS / PSNR of an image_errors dict."""
    if e.get("identical"):
        return "0 / 0 / identical"
    return f"{e['max_abs']:.0f} / {e['rms']:.2f} / {e['psnr_db']:.1f} dB"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines + [""]


def machine_text(m):
    """CPU model, family/model, core count and widest vector extension of a results file's machine."""
    flags = m.get("vector_flags", [])
    vectors = "AVX-512" if "avx512f" in flags else "AVX2, no AVX-512" if "avx2" in flags else "no AVX2"
    ident = f"{m['vendor']} family {m['family']} model {m['model']}, " if m.get("vendor") else ""
    return f"{m['cpu']} ({ident}{m['cores']} cores, {vectors})"


def build_text(b):
    """Compiler and kernel flags of a results file's build."""
    return (
        f"{b['compiler']['id']} {b['compiler']['version']} {' '.join(b['kernel_flags'])} (SPARSEGRID_ARCH={b['arch']})"
    )


def source_line(data, name):
    share = data.get("other_processes_cpu_share")
    busy = ""
    if share is not None:
        busy = f"; other processes used {100 * share:.0f} % of the machine's CPU time meanwhile"
        if share > OTHERS_NOTICEABLE:
            busy += " (**times pessimistic: the cores were shared**)"
    where = f" on {machine_text(data['machine'])}" if "machine" in data else ""
    if "build" in data:
        where += f", kernels built by {build_text(data['build'])}"
    return (
        f"_From `{name}`: mode {data.get('mode', '?')}, run {data.get('date', '?')} at commit "
        f"{data.get('commit', '?')}{where}{busy}._"
    )


class Report:
    """The lines of a report to be written to `out` from the results in the folder `results`; its
    sections are numbered in the order they start (heading)."""

    def __init__(self, results, out):
        self.results = results
        self.link_base = os.path.relpath(results, os.path.dirname(os.path.abspath(out)))
        self.lines = []
        self.sections = 0

    def load(self, name):
        return load(self.results, name)

    def heading(self, title):
        """The next section's numbered heading."""
        self.sections += 1
        self.add(f"## {self.sections}. {title}", "")

    def image(self, name, alt):
        if os.path.exists(os.path.join(self.results, name)):
            self.lines.append(f"![{alt}]({self.link_base}/{name})")
            self.lines.append("")

    def add(self, *lines):
        self.lines.extend(lines)
