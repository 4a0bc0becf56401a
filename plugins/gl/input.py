"""The viewer's keyboard and mouse: glfw callbacks turned into :class:`~.viewer.Viewer` actions.

Mouse: left-drag orbits, right- or middle-drag (or shift + left) pans, the wheel zooms; over the panel
the events go to ImGui (its sliders, the list's scrolling). Keys: see :data:`KEY_HELP`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .camera import VIEWS

if TYPE_CHECKING:
    from .viewer import Viewer

KEY_HELP = """\
    space  play / pause          left / right  step one frame back / forward (pauses)
    home / end  first / last     L  loop on/off                 F  four views on/off
    1 2 3 4  front, top, side, perspective camera              O  orthographic / perspective
    R  reset the camera          W  wireframe overlay           G  Gouraud / Phong shading
    P  panel on/off              Z  zero all sliders (back to the timeline)
    S or F12  screenshot (viewer_NNNN.png in the current folder)      Esc or Q  quit"""


class Input:
    """Installs the callbacks on the viewer's window; ``dragging`` while a mouse button is held."""

    def __init__(self, viewer: "Viewer"):
        self.viewer = viewer
        self.glfw = glfw = viewer.window.glfw
        self._drag: tuple[str, float, float, Any] | None = None
        h = viewer.window.handle
        glfw.set_key_callback(h, self._on_key)
        glfw.set_mouse_button_callback(h, self._on_button)
        glfw.set_cursor_pos_callback(h, self._on_cursor)
        glfw.set_scroll_callback(h, self._on_scroll)
        glfw.set_char_callback(h, lambda w, c: self._gui.on_char(c))

    @property
    def _gui(self):
        return self.viewer.panel.gui

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    def _fb_pos(self, x: float, y: float) -> tuple[float, float]:
        s = self.viewer.window.scale
        return x * s, y * s

    def _on_key(self, window, key, scancode, action, mods) -> None:
        self._gui.on_key(key, action, mods)
        if self._gui.wants_keyboard:
            return
        if action in (self.glfw.PRESS, self.glfw.REPEAT):
            self.key(key, mods)

    def key(self, key: int, mods: int = 0) -> None:
        """Handle a glfw key code."""
        glfw, v = self.glfw, self.viewer
        if key in (glfw.KEY_ESCAPE, glfw.KEY_Q):
            v.window.request_close()
        elif key == glfw.KEY_SPACE:
            v.pause() if v.playing else v.play()
        elif key == glfw.KEY_RIGHT:
            v.step(1, draw=False)
        elif key == glfw.KEY_LEFT:
            v.step(-1, draw=False)
        elif key == glfw.KEY_HOME:
            v.seek(0)
        elif key == glfw.KEY_END:
            v.seek(v.frame_count - 1)
        elif key == glfw.KEY_L:
            v.loop = not v.loop
        elif key == glfw.KEY_F:
            v.four = not v.four
        elif key == glfw.KEY_W:
            v.wireframe = not v.wireframe
        elif key == glfw.KEY_G:
            v.shading = "phong" if v.shading == "gouraud" else "gouraud"
        elif key == glfw.KEY_P:
            v.panel_on = not v.panel_on
        elif key == glfw.KEY_Z:
            v.reset_sliders()
        elif key == glfw.KEY_R:
            v.reset_camera()
        elif key == glfw.KEY_O:
            v.camera = v.camera.projection_toggled()
        elif key in (glfw.KEY_1, glfw.KEY_2, glfw.KEY_3, glfw.KEY_4):
            v.set_camera(VIEWS[key - glfw.KEY_1])
        elif key in (glfw.KEY_S, glfw.KEY_F12):
            v.save_screenshot()

    def _on_button(self, window, button, action, mods) -> None:
        glfw, v = self.glfw, self.viewer
        x, y = self._fb_pos(*glfw.get_cursor_pos(window))
        self._gui.on_button(button, action == glfw.PRESS)
        if action == glfw.RELEASE:
            self._drag = None
            return
        if self._gui.wants_mouse or (v.panel_on and x < v.panel_px()):
            return
        if button == glfw.MOUSE_BUTTON_LEFT and not (mods & glfw.MOD_SHIFT):
            self._drag = ("orbit", x, y, v.camera)
        else:
            self._drag = ("pan", x, y, v.camera)
        v.four = False

    def _on_cursor(self, window, cx, cy) -> None:
        self._gui.on_cursor(cx, cy)
        if self._drag is None:
            return
        v = self.viewer
        x, y = self._fb_pos(cx, cy)
        kind, x0, y0, start = self._drag
        _, _, w, h = v.view_rect()
        if kind == "orbit":
            v.camera = start.orbited(-(x - x0) * 180.0 / w, (y - y0) * 180.0 / h)
        else:
            v.camera = start.panned(-(x - x0) * 2.0 / h, (y - y0) * 2.0 / h)

    def _on_scroll(self, window, dx, dy) -> None:
        self._gui.on_scroll(dx, dy)
        v = self.viewer
        x, _ = self._fb_pos(*self.glfw.get_cursor_pos(window))
        if self._gui.wants_mouse or (v.panel_on and x < v.panel_px()):
            return
        v.camera = v.camera.zoomed(0.9 ** float(dy))
        v.four = False
