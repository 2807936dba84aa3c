"""The error messages VTK algorithms report, collected for assertions."""


class VTKErrors:
    """Collects the error messages an algorithm reports while it updates."""

    def __init__(self, *algorithms):
        from vtkmodules.util.misc import calldata_type
        from vtkmodules.util.vtkConstants import VTK_STRING

        self.messages = []

        @calldata_type(VTK_STRING)
        def collect(_obj, _event, message):
            self.messages.append(message)

        self._callback = collect
        for algorithm in algorithms:
            algorithm.AddObserver("ErrorEvent", collect)
            algorithm.GetExecutive().AddObserver("ErrorEvent", collect)

    def text(self):
        return "\n".join(self.messages)
