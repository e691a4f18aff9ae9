"""3-D views: a Meshcat viewer for models and simulation results, in a notebook, a saved page
or a live browser tab (served on 127.0.0.1 only)."""

from puma_control.viz.meshcat_viewer import MeshcatViewer
from puma_control.viz.result_pages import result_view, save_result_html
from puma_control.viz.result_scene import show_result

__all__ = ["MeshcatViewer", "result_view", "save_result_html", "show_result"]
