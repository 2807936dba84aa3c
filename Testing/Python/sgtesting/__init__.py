"""Helpers of the pytest suite, whose test files sit beside the modules they test
(<Module>/Testing/Python/test_*.py; Testing/Python/ for install, setup, benchmarks and hosts).

Testing/Python is on the tests' sys.path (pytest.ini, and PYTHONPATH under ctest), so a test file
imports them as `from sgtesting.<module> import ...`:

    fields            test functions on the unit cube
    reference_scenes  the built-in scenes written again in numpy
    interop           points, boxes and checks of the SG++ and Tasmanian tests
    sgpp_grids, tasmanian_grids   grids made by the libraries themselves (the references)
    vtk_errors        the error messages of VTK algorithms
    rendering         a fixed camera, rays through the box, the images of a mapper
    images            reading PNG files and checking that one is whole
    baselines         regression images (the naming rule of the baselines)
    paths             the project's scripts, the ParaView tests' child scripts, shared data
    processes         MPI's environment, jobs, /proc, bounded waits, pvserver, several child
                      scripts in one process (run_scripts, which runs one_process.py)
    long_render       a render to inject faults into, and what it must leave behind
    testhosts         test hosts made of network namespaces
    fixtures          the fixtures rng, jobs and baselines
"""
