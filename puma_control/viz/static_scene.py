"""A Meshcat scene kept in this process, written as one self-contained HTML page.

Meshcat's ``Visualizer`` sends every drawing command to a *window*. Its own window talks to a
server process over ZeroMQ, and that server keeps the scene tree and writes the static page.
:class:`SceneRecorder` is a window that keeps the same scene tree here instead, with meshcat's
own tree and command encoding, so that a page (or a notebook cell) needs no server, no socket
and no network at all. The page carries meshcat's viewer (three.js included) inside it.
"""

from __future__ import annotations

import html
from pathlib import Path

import umsgpack
from meshcat.servers.tree import SceneTree, find_node, walk
from meshcat.servers.zmqserver import VIEWER_ROOT, create_command

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title></head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{commands}
</script>
{legend}
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#puma-control-legend {{ position: absolute; left: 8px; bottom: 8px; padding: 6px 10px;
  background: rgba(255, 255, 255, 0.85); font: 13px sans-serif; border-radius: 4px; }}
</style>
</body>
</html>
"""


def _split(path: str) -> list[str]:
    return [part for part in path.split("/") if part]


class SceneRecorder:
    """A meshcat window that records the scene in this process (no server, no socket).

    Pass it as ``meshcat.Visualizer(window=SceneRecorder())``. It applies the commands to a
    scene tree the way meshcat's server does (objects, transforms, properties, animations,
    deletions) and writes the tree as a page with :meth:`html`.
    """

    web_url = None  # no server: there is no page to browse to

    def __init__(self) -> None:
        self.tree = SceneTree()

    def send(self, command) -> None:
        """Apply one meshcat command to the scene tree.

        Args:
            command: A meshcat command (``SetObject``, ``SetTransform``, ``SetProperty``,
                ``SetAnimation``, ``Delete``, or any object whose ``lower()`` gives such a
                command's dict).
        """
        data = command.lower()
        kind, path = data["type"], _split(data.get("path", ""))
        packed = umsgpack.packb(data)
        if kind == "set_transform":
            find_node(self.tree, path).transform = packed
        elif kind == "set_object":
            node = find_node(self.tree, path)
            node.object, node.properties = packed, []
        elif kind == "set_property":
            find_node(self.tree, path).properties.append(packed)
        elif kind == "set_animation":
            find_node(self.tree, path).animation = packed
        elif kind == "delete":
            if not path:
                self.tree = SceneTree()
            else:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
        # Other commands (capture_image) need a browser; a recorded scene ignores them.

    def commands(self) -> list[bytes]:
        """The scene as msgpack-encoded commands, in the order a page replays them."""
        out: list[bytes] = []
        for node in walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                out.append(node.animation)
        return out

    def html(self, *, title: str = "puma-control 3-D view", legend: str = "") -> str:
        """The scene as one HTML page that opens in a browser from a file.

        Args:
            title: The page's title.
            legend: Plain text shown in a box at the bottom left (empty: no box).
        """
        viewer_js = (Path(VIEWER_ROOT) / "main.min.js").read_text(encoding="utf-8")
        legend_html = f'<div id="puma-control-legend">{html.escape(legend)}</div>' if legend else ""
        return _PAGE.format(
            title=html.escape(title),
            viewer_js=viewer_js,
            commands="".join(create_command(data) for data in self.commands()),
            legend=legend_html,
        )

    def get_scene(self) -> str:
        """The page without a legend (what meshcat's ``Visualizer.static_html`` asks for)."""
        return self.html()

    def close(self) -> None:
        """Nothing to stop: a recorded scene has no server."""
