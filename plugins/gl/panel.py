"""The viewer's side panel in Dear ImGui (the toolkit the editor uses too, :mod:`.imgui_layer`).

:class:`SliderPanel` draws the title, the play state, the scrub bar, a scrolling list of the
:mod:`.sliders` (AUs with their FACS letter, expressions) and the key help in one ImGui window down
the left of the window, and reports what the user moved. Each slider's ``rect`` is set to where it
was drawn (framebuffer pixels, y from the top), for tests and scripts.
"""

from __future__ import annotations

from typing import Callable

from .imgui_layer import ImGuiLayer
from .sliders import Slider, Sliders

PANEL_WIDTH = 300  # window units
PANEL_BG = (0.11, 0.12, 0.14, 1.0)
HELP = ("space play  </> step  L loop", "1-4 view  F four  W wire  G shading", "S shot  Z zero  P panel  Q quit")

#: ``on_change(slider, value)``: the user moved ``slider`` to ``value`` (0..1).
OnChange = Callable[[Slider, float], None]


class SliderPanel:
    """The panel over ``sliders`` in an ImGui layer on ``window``; ``on_change`` hears the user."""

    def __init__(self, window, sliders: Sliders, on_change: OnChange):
        self.window = window
        self.gui = ImGuiLayer(window)
        self.sliders = sliders
        self.on_change = on_change
        self._scroll_to: str | None = None

    @property
    def wants_mouse(self) -> bool:
        return self.gui.wants_mouse

    def scroll_to(self, key: str) -> None:
        """Scroll the list so the slider ``key`` is in view at the next draw."""
        self._scroll_to = key

    def draw(self, title: str, status: str, live: bool, visible: bool = True) -> None:
        """Draw the panel (when ``visible``) into the window's framebuffer."""
        g = self.gui
        imgui = g.imgui
        g.new_frame()
        for sl in self.sliders:
            sl.rect = (0, 0, 0, 0)
        if visible:
            self._window(imgui, title, status, live)
        g.render()

    def _window(self, imgui, title: str, status: str, live: bool) -> None:
        _, wh = self.window.size
        imgui.set_next_window_pos(imgui.ImVec2(0, 0))
        imgui.set_next_window_size(imgui.ImVec2(PANEL_WIDTH, wh))
        flags = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize | imgui.WindowFlags_.no_collapse
        flags |= imgui.WindowFlags_.no_title_bar
        imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(*PANEL_BG))
        imgui.begin("facs-engine viewer", None, flags)
        imgui.text(title)
        imgui.text_disabled(status)
        imgui.push_item_width(-1)
        self._slider(imgui, self.sliders.get("scrub"), "##scrub", live)
        imgui.pop_item_width()
        help_h = imgui.get_text_line_height_with_spacing() * (len(HELP) + 1)
        imgui.begin_child("sliders", imgui.ImVec2(0, -help_h))
        for kind, heading in (("au", "Action units"), ("expression", "Expressions")):
            items = self.sliders.of_kind(kind)
            if not items:
                continue
            imgui.separator_text(heading)
            for sl in items:
                label = f"{sl.label:<5s} {sl.letter}" if kind == "au" else sl.label[:14]
                imgui.text(label)
                imgui.same_line(96 if kind == "expression" else 66)
                imgui.push_item_width(-1)
                self._slider(imgui, sl, f"##{sl.key}", live)
                imgui.pop_item_width()
        imgui.end_child()
        imgui.separator()
        for line in HELP:
            imgui.text_disabled(line)
        imgui.end()
        imgui.pop_style_color()

    def _slider(self, imgui, sl: Slider, label: str, live: bool) -> None:
        accent = live and sl.kind != "scrub"
        if accent:
            imgui.push_style_color(imgui.Col_.slider_grab, imgui.ImVec4(0.95, 0.6, 0.2, 1.0))
        changed, value = imgui.slider_float(label, float(sl.value), 0.0, 1.0, "%.2f")
        if accent:
            imgui.pop_style_color()
        if self._scroll_to == sl.key:
            imgui.set_scroll_here_y(0.5)
            self._scroll_to = None
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        s = self.window.scale
        sl.rect = (lo.x * s, lo.y * s, (hi.x - lo.x) * s, (hi.y - lo.y) * s)
        if changed:
            self.on_change(sl, float(value))

    def release(self) -> None:
        self.gui.release()
