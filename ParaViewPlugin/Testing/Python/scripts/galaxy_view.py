"""The galaxy as the client scripts beside this file show it: `from galaxy_view import show_galaxy`
(a script's own folder is on its sys.path)."""

from paraview import simple


def show_galaxy(level, size):
    """The galaxy scene of `level` in a new render view of `size`, shown as a Sparse Grid Volume with
    the "sparsegrid" colour map and opacity: (source, view, representation)."""
    src = simple.SparseGridSource(Scene="galaxy", Level=level)
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    rep = simple.Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.LookupTable = simple.GetColorTransferFunction("sparsegrid")
    rep.ScalarOpacityFunction = simple.GetOpacityTransferFunction("sparsegrid")
    return src, view, rep
