"""The plugin's Render Mode menu is sgRayCaster.h's table of render modes, entry for entry: the
XML cannot import the table, so this test holds the literal XML to it (values, labels, order, the
default and the Slice decorator). Needs the sparsegrid module, not ParaView."""

# ctest labels: paraview
import pathlib
import xml.etree.ElementTree as ET

import sparsegrid
from sparsegrid import RENDER_MODE_LABELS, RENDER_MODES

PLUGIN = pathlib.Path(__file__).resolve().parents[2]
PROPERTY = "SparseGridRenderMode"


def plugin_xml():
    """(file name, root element) of every server-manager XML of the plugin."""
    return [(path.name, ET.parse(path).getroot()) for path in sorted(PLUGIN.glob("*.xml"))]


def render_mode_properties():
    return [
        (name, element)
        for name, root in plugin_xml()
        for element in root.iter("IntVectorProperty")
        if element.get("name") == PROPERTY
    ]


def test_the_render_mode_menu_is_the_table_of_render_modes():
    properties = render_mode_properties()
    assert [name for name, _ in properties] == ["SparseGridVolume.xml"]  # one menu
    _, element = properties[0]
    assert element.get("command") == "SetRenderMode"
    (domain,) = element.findall("EnumerationDomain")
    entries = [(int(entry.get("value")), entry.get("text")) for entry in domain.findall("Entry")]
    assert entries == list(enumerate(RENDER_MODE_LABELS)), (
        "ParaViewPlugin/SparseGridVolume.xml's SparseGridRenderMode entries must be "
        "sparsegrid::RenderModeTable's labels in its order (value = index)"
    )
    # The property starts where the mapper does.
    assert int(element.get("default_values")) == sparsegrid.vtkSparseGridRayCastMapper().GetRenderMode()


def test_what_depends_on_the_render_mode_names_it_by_the_table():
    """Decorators that show a property for one mode use that mode's value in the table."""
    decorators = [
        (name, decorator)
        for name, root in plugin_xml()
        for decorator in root.iter("PropertyWidgetDecorator")
        if decorator.get("property") == PROPERTY
    ]
    assert decorators, "the Slice Type shows in Slice mode only"
    for name, decorator in decorators:
        assert int(decorator.get("value")) in range(len(RENDER_MODES)), name
    (slice_type,) = [
        element
        for _, root in plugin_xml()
        for element in root.iter("ProxyProperty")
        if element.get("name") == "SparseGridSliceFunction"
    ]
    (decorator,) = slice_type.iter("PropertyWidgetDecorator")
    assert int(decorator.get("value")) == RENDER_MODES.index("slice")
