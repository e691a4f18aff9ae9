"""3-D views: a Meshcat viewer for models and simulation results."""

from puma_control.viz.meshcat_viewer import MeshcatViewer, save_result_html

__all__ = ["MeshcatViewer", "save_result_html"]
