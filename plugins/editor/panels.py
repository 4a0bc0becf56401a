"""The editor's ImGui windows: the menu bar, the tool panel (lattice, components, muscles, landmarks),
the problems list, and the message shown when a face cannot be loaded.

Each function draws one part for one frame and calls the :class:`~.app.Editor` (``ed``) for what the
user asked; none of them keeps state of its own except what ImGui keeps.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .app import Editor

PANEL_WIDTH = 340
TOOLS = ("move", "scale", "height")
#: Cell size (pixels) of the (row, col) grid a muscle's block is picked in.
GRID_CELL = 5


def menu_bar(ed: "Editor", imgui) -> float:
    """The main menu; returns its height (window units)."""
    height = 0.0
    if imgui.begin_main_menu_bar():
        if imgui.begin_menu("File"):
            if imgui.menu_item_simple("Save", "Ctrl+S"):
                ed.save_interactive()
            if imgui.menu_item_simple("Reload from disk"):
                ed.reload()
            imgui.separator()
            if imgui.menu_item_simple("Quit", "Ctrl+Q"):
                ed.window.request_close()
            imgui.end_menu()
        if imgui.begin_menu("Edit"):
            s = ed.session
            if imgui.menu_item_simple("Undo", "Ctrl+Z", enabled=bool(s and s.doc.undo_stack)):
                ed.undo()
            if imgui.menu_item_simple("Redo", "Ctrl+Y", enabled=bool(s and s.doc.redo_stack)):
                ed.redo()
            imgui.end_menu()
        if imgui.begin_menu("View"):
            if imgui.menu_item_simple("All four views", "", ed.layout.maximised is None):
                ed.layout.maximised = None
            for v in ("front", "top", "side", "perspective"):
                if imgui.menu_item_simple(f"Maximise {v}", "", ed.layout.maximised == v):
                    ed.layout.maximised = v
            if imgui.menu_item_simple("Reset cameras", "Home"):
                ed.cameras.reset()
            imgui.end_menu()
        height = imgui.get_window_height()
        imgui.end_main_menu_bar()
    return height


def tool_panel(ed: "Editor", imgui, top: float, height: float) -> None:
    imgui.set_next_window_pos(imgui.ImVec2(0, top))
    imgui.set_next_window_size(imgui.ImVec2(PANEL_WIDTH, height))
    flags = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize | imgui.WindowFlags_.no_collapse
    imgui.begin("Tools", None, flags)
    s = ed.session
    name = s.doc.path.name if s else ed.path.name
    imgui.text(f"{name}{' *' if s and s.doc.modified else ''}")
    if ed.message:
        imgui.text_wrapped(ed.message)
    if s is not None:
        _lattice(ed, imgui)
        _components(ed, imgui)
        _muscles(ed, imgui)
        _landmarks(ed, imgui)
        _problems(ed, imgui)
    imgui.end()


def _lattice(ed: "Editor", imgui) -> None:
    s = ed.session
    if not imgui.collapsing_header("Lattice", imgui.TreeNodeFlags_.default_open):
        return
    n, m = s.shape
    imgui.text(f"{n} rows x {m} columns (designed half)")
    if imgui.arrow_button("##rowup", imgui.Dir.left):
        ed.step_row(-1)
    imgui.same_line()
    if imgui.arrow_button("##rowdown", imgui.Dir.right):
        ed.step_row(1)
    imgui.same_line()
    imgui.set_next_item_width(120)
    changed, row = imgui.slider_int("row", s.row, 0, n - 1)
    if changed:
        s.row = row
        s.version += 1
    imgui.same_line()
    creases = s.doc.get(("lattice", "creases")) if s.doc.has(("lattice", "creases")) else []
    on = s.row in creases
    if imgui.checkbox("crease", on)[0]:
        s.toggle_crease()
    if imgui.button("Select row"):
        ed.select(row=s.row)
    imgui.same_line()
    if imgui.button("Select column"):
        col = s.selection[-1][1] if s.selection and s.selection[-1][0] >= 0 else 0
        ed.select(col=col)
    imgui.same_line()
    if imgui.button("Clear"):
        ed.select(points=[])
    col = s.selection[-1][1] if s.selection and s.selection[-1][0] >= 0 else None
    for label, action in (
        ("+ row below", lambda: s.insert_row(s.row)),
        ("- row", lambda: s.delete_row(s.row)),
        ("+ column after", (lambda: s.insert_column(col)) if col is not None else None),
        ("- column", (lambda: s.delete_column(col)) if col is not None else None),
    ):
        if label != "+ row below":
            imgui.same_line()
        imgui.begin_disabled(action is None)
        if imgui.small_button(label) and action is not None:
            ed.run_action(action)
        imgui.end_disabled()
    imgui.text("Tool:")
    for t in TOOLS:
        imgui.same_line()
        if imgui.radio_button(t, ed.tool == t):
            ed.tool = t
    imgui.text("Axes:")
    for k, axis in enumerate("xyz"):
        imgui.same_line()
        ed.axes[k] = imgui.checkbox(axis, ed.axes[k])[1]
    sel = s.selection
    if sel:
        pts = np.array([s.point(p) for p in sel])
        label = f"point {sel[0]}" if len(sel) == 1 else f"{len(sel)} points (centroid)"
        imgui.text(label if sel[0][0] >= 0 else "crown")
        c = pts.mean(axis=0)
        changed, xyz = imgui.input_float3("x y z cm", [float(v) for v in c], "%.3f", imgui.InputTextFlags_.enter_returns_true)
        if changed:
            if len(sel) == 1:
                s.set_point(sel[0], xyz)
            else:
                s.move(np.asarray(xyz) - c)
    else:
        imgui.text_disabled("click a crossing; drag: box select; shift adds")


def _components(ed: "Editor", imgui) -> None:
    s = ed.session
    comps = s.doc.data.get("components") or {}
    if not comps or not imgui.collapsing_header("Components"):
        return
    for name in comps:
        if imgui.selectable(f"{name} ({comps[name].get('kind', '?')})", s.component == name)[0]:
            s.component = name if s.component != name else None
    name = s.component
    if name is None:
        imgui.text_disabled("pick one here or click it in a view")
        return
    place = comps[name].get("place") or {}
    base = ("components", name, "place")
    for key, default, speed in (("translate", [0.0, 0.0, 0.0], 0.01), ("rotate_deg", [0.0, 0.0, 0.0], 0.5)):
        val = [float(v) for v in place.get(key, default)]
        changed, new = imgui.drag_float3(f"{key}##{name}", val, speed, 0.0, 0.0, "%.3f")
        _edit_value(ed, imgui, base + (key,), new, changed, f"{name} {key}")
    scale = place.get("scale", 1.0)
    if isinstance(scale, list):
        changed, new = imgui.drag_float3(f"scale##{name}", [float(v) for v in scale], 0.005, 0.01, 100.0, "%.3f")
    else:
        changed, new = imgui.drag_float(f"scale##{name}", float(scale), 0.005, 0.01, 100.0, "%.3f")
    _edit_value(ed, imgui, base + ("scale",), new, changed, f"{name} scale")


def _edit_value(ed: "Editor", imgui, path: tuple, value, changed: bool, label: str) -> None:
    """A dragged or typed field: one undoable edit from activation to release."""
    s = ed.session
    if imgui.is_item_activated():
        s.doc.begin(label)
    if changed:
        s.set(path, value, label)
    if imgui.is_item_deactivated():
        s.doc.commit()
        s.validate()


def _muscles(ed: "Editor", imgui) -> None:
    s = ed.session
    muscles = s.doc.data.get("muscles") or {}
    if not muscles or not imgui.collapsing_header("Muscles", imgui.TreeNodeFlags_.default_open):
        return
    imgui.begin_child("muscle list", imgui.ImVec2(0, 110))
    for name in muscles:
        if imgui.selectable(name, s.muscle == name)[0]:
            ed.select(muscle=name if s.muscle != name else None)
    imgui.end_child()
    if s.muscle is None:
        imgui.text_disabled("pick a muscle: its fibres, radius and block show")


def muscle_window(ed: "Editor", imgui, right: float, top: float) -> None:
    """The selected muscle: a, d, fibre ends, the block on the (row, col) grid, the AU preview."""
    s = ed.session
    name = s.muscle
    muscles = s.doc.data.get("muscles") or {}
    if name is None or name not in muscles:
        return
    mu = muscles[name]
    imgui.set_next_window_pos(imgui.ImVec2(right - 6, top + 6), imgui.Cond_.appearing, imgui.ImVec2(1.0, 0.0))
    imgui.begin(f"Muscle {name}###muscle", None, imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.always_auto_resize)
    imgui.push_item_width(190)
    base = ("muscles", name)
    changed, a = imgui.drag_float("radius a (cm)", float(mu.get("radius", 1.0)), 0.01, 0.05, 20.0, "%.3f")
    _edit_value(ed, imgui, base + ("radius",), a, changed, f"{name} radius")
    changed, d = imgui.drag_float("max stretch d", float(mu.get("max_stretch", 0.0)), 0.005, 0.0, 5.0, "%.3f")
    _edit_value(ed, imgui, base + ("max_stretch",), d, changed, f"{name} d")
    for k, f in enumerate(mu.get("fibres") or []):
        for end in ("bone", "skin"):
            changed, xyz = imgui.drag_float3(f"fibre {k} {end}", [float(v) for v in f[end]], 0.01, 0.0, 0.0, "%.3f")
            _edit_value(ed, imgui, base + ("fibres", k, end), xyz, changed, f"{name} fibre {k} {end}")
    block = mu.get("block") or {"rows": [0, 0], "cols": [0, 0]}
    imgui.text(f"block rows {block['rows'][0]}..{block['rows'][1]}  cols {block['cols'][0]}..{block['cols'][1]}")
    _block_grid(ed, imgui, name, block)
    aus = s.aus_using(name)
    if aus:
        imgui.text("Preview (live):")
        for n in aus:
            ref = f"AU{n}"
            cur = next((v for r, v in s.preview.items() if r.number == n), 0.0)
            changed, v = imgui.slider_float(ref, float(cur), 0.0, 1.0, "%.2f")
            if changed:
                ed.preview({ref: v})
    imgui.pop_item_width()
    imgui.end()


def _block_grid(ed: "Editor", imgui, name: str, block: dict) -> None:
    """The logical lattice as a (row, col) grid: the block drawn on it; drag over cells to re-pick it."""
    s = ed.session
    n, m = s.shape
    cell = GRID_CELL
    origin = imgui.get_cursor_screen_pos()
    size = imgui.ImVec2(m * cell, n * cell)
    imgui.invisible_button(f"grid##{name}", size)
    dl = imgui.get_window_draw_list()
    col32 = imgui.get_color_u32
    x0, y0 = origin.x, origin.y
    dl.add_rect_filled(origin, imgui.ImVec2(x0 + size.x, y0 + size.y), col32(imgui.ImVec4(0.12, 0.13, 0.16, 1)))
    for i in range(0, n, 5):
        dl.add_line(imgui.ImVec2(x0, y0 + i * cell), imgui.ImVec2(x0 + size.x, y0 + i * cell), col32(imgui.ImVec4(0.25, 0.27, 0.3, 1)))
    for j in range(0, m, 5):
        dl.add_line(imgui.ImVec2(x0 + j * cell, y0), imgui.ImVec2(x0 + j * cell, y0 + size.y), col32(imgui.ImVec4(0.25, 0.27, 0.3, 1)))
    (r0, r1), (c0, c1) = block["rows"], block["cols"]
    hover = None
    if imgui.is_item_hovered() or imgui.is_item_active():
        mp = imgui.get_mouse_pos()
        hover = (int(np.clip((mp.y - y0) // cell, 0, n - 1)), int(np.clip((mp.x - x0) // cell, 0, m - 1)))
    if imgui.is_item_activated() and hover is not None:
        ed.grid_anchor = hover
    if imgui.is_item_active() and ed.grid_anchor is not None and hover is not None:
        a = ed.grid_anchor
        r0, r1 = sorted((a[0], hover[0]))
        c0, c1 = sorted((a[1], hover[1]))
    if imgui.is_item_deactivated() and ed.grid_anchor is not None and hover is not None:
        a = ed.grid_anchor
        ed.grid_anchor = None
        ed.set_block(name, (a[0], hover[0]), (a[1], hover[1]))
    orange = col32(imgui.ImVec4(1.0, 0.5, 0.1, 0.8))
    dl.add_rect_filled(imgui.ImVec2(x0 + c0 * cell, y0 + r0 * cell), imgui.ImVec2(x0 + (c1 + 1) * cell, y0 + (r1 + 1) * cell), orange)
    yellow = col32(imgui.ImVec4(1.0, 0.85, 0.2, 1.0))
    dl.add_line(imgui.ImVec2(x0, y0 + (s.row + 0.5) * cell), imgui.ImVec2(x0 + size.x, y0 + (s.row + 0.5) * cell), yellow)
    if hover is not None:
        imgui.set_tooltip(f"row {hover[0]}, col {hover[1]}")
    ed.grid_origin = (x0, y0)


def _landmarks(ed: "Editor", imgui) -> None:
    s = ed.session
    lms = s.doc.data.get("landmarks") or {}
    if not lms or not imgui.collapsing_header("Landmarks"):
        return
    imgui.begin_child("landmark list", imgui.ImVec2(0, 100))
    for name, lm in lms.items():
        if imgui.selectable(f"{name}  ({lm.get('row')}, {lm.get('col')})", s.landmark == name)[0]:
            ed.select(landmark=name if s.landmark != name else None)
    imgui.end_child()
    if s.landmark is not None:
        can = bool(s.selection) and s.selection[-1][0] >= 0
        imgui.begin_disabled(not can)
        if imgui.button(f"Snap {s.landmark} to the selected crossing"):
            s.snap_landmark(s.landmark)
        imgui.end_disabled()


def _problems(ed: "Editor", imgui) -> None:
    s = ed.session
    label = f"Problems ({len(s.problems)})###problems"
    if not imgui.collapsing_header(label, imgui.TreeNodeFlags_.default_open):
        return
    if s.error and not s.problems:
        imgui.text_colored(imgui.ImVec4(1, 0.4, 0.4, 1), s.error)
    if not s.problems:
        imgui.text_colored(imgui.ImVec4(0.5, 0.9, 0.5, 1), "valid: no problems")
    for p in s.problems:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(imgui.ImVec4(1, 0.45, 0.4, 1), str(p))
        imgui.pop_text_wrap_pos()


def load_error(ed: "Editor", imgui, width: float, height: float) -> None:
    """A face that cannot be loaded: its located problems, and that the editor watches the file."""
    imgui.set_next_window_pos(imgui.ImVec2(PANEL_WIDTH + 20, 60))
    imgui.set_next_window_size(imgui.ImVec2(max(width - PANEL_WIDTH - 40, 200), min(height - 80, 400)))
    imgui.begin("Cannot load the face", None, imgui.WindowFlags_.no_collapse)
    imgui.push_text_wrap_pos(0.0)
    imgui.text_colored(imgui.ImVec4(1, 0.45, 0.4, 1), ed.load_error or (ed.session.error if ed.session else "") or "")
    imgui.pop_text_wrap_pos()
    imgui.separator()
    if ed.session is None:
        imgui.text_wrapped(f"Fix {ed.path} in a text editor: the editor reloads it when it changes on disk.")
    else:
        imgui.text_wrapped("Fix it in the tool panel (the problems list says where), undo the last edit, or fix "
                           f"{ed.path} in a text editor: the editor reloads it when it changes on disk.")
    imgui.end()


def view_labels(ed: "Editor", imgui, rects: dict) -> None:
    """Each view's name in its corner, and the box being dragged out."""
    dl = imgui.get_foreground_draw_list()
    scale = ed.window.scale
    white = imgui.get_color_u32(imgui.ImVec4(1, 1, 1, 0.85))
    for view, (x, y, w, h) in rects.items():
        dl.add_text(imgui.ImVec2(x / scale + 6, y / scale + 4), white, view + ("  (maximised)" if ed.layout.maximised else ""))
    box = ed.box_rect()
    if box is not None:
        x0, y0, x1, y1 = (v / scale for v in box)
        dl.add_rect(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), imgui.get_color_u32(imgui.ImVec4(0.2, 1, 0.9, 1)))
