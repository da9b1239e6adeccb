"""Writing a figure as the figure scripts here do: a PNG and, unless told
otherwise, a PDF of the same name beside it; the figure is then closed."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save_figure(fig, out_png, pdf=True, dpi=150, **savefig_args):
    """Saves `fig` to out_png (and out.pdf if pdf) and closes it."""
    fig.savefig(out_png, dpi=dpi, **savefig_args)
    if pdf:
        fig.savefig(os.path.splitext(out_png)[0] + ".pdf", **savefig_args)
    plt.close(fig)


def report_written(prog, out_png, pdf, skipped):
    """The closing lines of a table-figure script: skipped rows on stderr, files written on stdout."""
    if skipped:
        print(f"{prog}: skipped {skipped} failed or non-positive row(s)", file=sys.stderr)
    print(f"wrote {out_png}" + (" and " + os.path.splitext(out_png)[0] + ".pdf" if pdf else ""))
