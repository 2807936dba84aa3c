# Run inside the ParaView GUI's Python shell by the GUI tests' playback scripts (GUI/*.xml):
#   import os; exec(open(os.environ["SPARSEGRID_GUI_RECORD"]).read())   defines sg_record
#   sg_record("name")   writes name.png (the active view) and name.json (what its shown representations hold)
# into $SPARSEGRID_GUI_OUT. The image is the view's capture (vtkSMViewProxy::CaptureWindow), taken without
# SaveScreenshot, which a running Python trace would record. A failure goes to error.txt for the test.
import json
import os
import traceback


def sg_record(name):
    out = os.environ["SPARSEGRID_GUI_OUT"]
    try:
        from paraview import simple
        from vtkmodules.vtkIOImage import vtkPNGWriter

        view = simple.GetActiveView()
        shown = {}
        for key, source in simple.GetSources().items():
            rep = simple.GetDisplayProperties(source, view)
            if not rep.Visibility:
                continue
            entry = {
                "xml_name": source.GetXMLName(),
                "representation": rep.GetProperty("Representation").GetElement(0),
                "color_by": [str(item) for item in rep.ColorArrayName],
            }
            for prop in ("SparseGridRenderMode", "SparseGridLevelOfDetail", "SparseGridEpsilon"):
                if rep.GetProperty(prop) is not None:
                    entry[prop] = rep.GetProperty(prop).GetData()  # an enumeration's is its text
            plane = rep.GetProperty("SparseGridSliceFunction") and rep.SparseGridSliceFunction
            if plane is not None:
                entry["slice"] = {"origin": list(plane.Origin), "normal": list(plane.Normal)}
            lut, pwf = rep.LookupTable, rep.GetProperty("ScalarOpacityFunction") and rep.ScalarOpacityFunction
            if lut is not None:
                entry["lut"] = {
                    "name": simple.servermanager.ProxyManager().GetProxyName("lookup_tables", lut),
                    "rgb_points": list(lut.RGBPoints),
                    "automatic_rescale": lut.GetProperty("AutomaticRescaleRangeMode").GetData(),
                    "opacity": list(lut.ScalarOpacityFunction.Points),
                    "same_opacity": pwf is not None and pwf.SMProxy is lut.ScalarOpacityFunction.SMProxy,
                }
            shown[key[0]] = entry
        # The view's image as a screenshot takes it: complete, also where a client-server GUI's
        # still renders are passes that it refines from the event loop.
        image = view.SMProxy.CaptureWindow(1)
        writer = vtkPNGWriter()
        writer.SetInputData(image)
        writer.SetFileName(os.path.join(out, name + ".png"))
        writer.Write()
        record = {"view_size": list(view.ViewSize), "image_size": list(image.GetDimensions()[:2]), "shown": shown}
        text = json.dumps(record, indent=1)
        with open(os.path.join(out, name + ".json"), "w") as f:
            f.write(text)
    except Exception:
        with open(os.path.join(out, "error.txt"), "a") as f:
            f.write(f"sg_record({name!r}):\n{traceback.format_exc()}")
