"""Dear ImGui (the ``imgui-bundle`` package) on a glfw window, drawn with moderngl: one GUI toolkit
for the viewer's panel and the editor's tool windows.

:class:`ImGuiLayer` owns an ImGui context for one :class:`.window.Window`:

* input: the window's glfw events are fed to ImGui by :meth:`on_key`, :meth:`on_char`,
  :meth:`on_cursor`, :meth:`on_button`, :meth:`on_scroll` (the application's own input handler calls
  them first and acts itself only when :attr:`wants_mouse` / :attr:`wants_keyboard` are false);
* drawing: :meth:`new_frame`, the application's ``imgui.*`` calls, then :meth:`render`, which draws
  ImGui's draw lists with a moderngl program into the window's framebuffer. Font atlas textures are
  created and updated by the renderer (ImGui 1.92's ``RendererHasTextures`` protocol).

The renderer is ours (about what imgui-bundle's PyOpenGL back end does) so the GUI shares the
moderngl context and needs no PyOpenGL. imgui_bundle is imported when a layer is made.
"""

from __future__ import annotations

import ctypes
import time

import numpy as np

from facs_engine.errors import FacsError

_VERT = """
#version 330
uniform mat4 u_proj;
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_col;
out vec2 v_uv;
out vec4 v_col;
void main() { v_uv = in_uv; v_col = in_col; gl_Position = u_proj * vec4(in_pos, 0.0, 1.0); }
"""
_FRAG = """
#version 330
uniform sampler2D u_tex;
in vec2 v_uv;
in vec4 v_col;
out vec4 f_col;
void main() { f_col = v_col * texture(u_tex, v_uv); }
"""


def require_imgui():
    """The ``imgui`` module of imgui_bundle, or a FacsError naming the extra to install."""
    try:
        from imgui_bundle import imgui
    except ImportError as exc:
        raise FacsError(f"the GUI needs the Python package imgui-bundle ({exc}): pip install -e '.[render]'") from None
    return imgui


def _key_map(glfw, imgui) -> dict[int, int]:
    K = imgui.Key
    m = {
        glfw.KEY_TAB: K.tab, glfw.KEY_LEFT: K.left_arrow, glfw.KEY_RIGHT: K.right_arrow, glfw.KEY_UP: K.up_arrow,
        glfw.KEY_DOWN: K.down_arrow, glfw.KEY_PAGE_UP: K.page_up, glfw.KEY_PAGE_DOWN: K.page_down,
        glfw.KEY_HOME: K.home, glfw.KEY_END: K.end, glfw.KEY_INSERT: K.insert, glfw.KEY_DELETE: K.delete,
        glfw.KEY_BACKSPACE: K.backspace, glfw.KEY_SPACE: K.space, glfw.KEY_ENTER: K.enter,
        glfw.KEY_KP_ENTER: K.keypad_enter, glfw.KEY_ESCAPE: K.escape, glfw.KEY_LEFT_CONTROL: K.left_ctrl,
        glfw.KEY_RIGHT_CONTROL: K.right_ctrl, glfw.KEY_LEFT_SHIFT: K.left_shift, glfw.KEY_RIGHT_SHIFT: K.right_shift,
        glfw.KEY_LEFT_ALT: K.left_alt, glfw.KEY_RIGHT_ALT: K.right_alt, glfw.KEY_MINUS: K.minus,
        glfw.KEY_PERIOD: K.period,
    }  # fmt: skip
    for c in "ACVXYZ":  # the shortcuts ImGui's text fields use
        m[getattr(glfw, f"KEY_{c}")] = getattr(K, c.lower())
    for d in range(10):
        m[getattr(glfw, f"KEY_{d}")] = getattr(K, f"_{d}", None) or getattr(K, f"keypad{d}")
    return m


class ImGuiLayer:
    """An ImGui context drawing into ``window`` (a :class:`.window.Window`) with its moderngl context."""

    def __init__(self, window, font_scale: float = 1.0):
        self.imgui = imgui = require_imgui()
        self.window, self.glfw, self.ctx = window, window.glfw, window.ctx
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        io = self.io = imgui.get_io()
        io.set_ini_filename("")  # no imgui.ini beside the user's files
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        style = imgui.get_style()
        if hasattr(style, "font_scale_main"):  # ImGui 1.92's name for the global font scale
            style.font_scale_main = font_scale
        max_tex = int(self.ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096))
        imgui.get_platform_io().renderer_texture_max_width = max_tex
        imgui.get_platform_io().renderer_texture_max_height = max_tex
        imgui.style_colors_dark()
        self.prog = self.ctx.program(vertex_shader=_VERT, fragment_shader=_FRAG)
        self.vbo = self.ctx.buffer(reserve=1 << 16, dynamic=True)
        self.ibo = self.ctx.buffer(reserve=1 << 16, dynamic=True)
        self.vao = self.ctx.vertex_array(
            self.prog, [(self.vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_col")], index_buffer=self.ibo, index_element_size=imgui.INDEX_SIZE
        )
        self.textures: dict[int, object] = {}
        self._next_tex = 1
        self._keys = _key_map(self.glfw, imgui)
        self._last = None

    # -- input --------------------------------------------------------------------------------------
    def activate(self) -> None:
        self.imgui.set_current_context(self.context)

    @property
    def wants_mouse(self) -> bool:
        return bool(self.io.want_capture_mouse)

    @property
    def wants_keyboard(self) -> bool:
        return bool(self.io.want_capture_keyboard)

    def on_key(self, key: int, action: int, mods: int) -> None:
        self.activate()
        glfw, imgui, io = self.glfw, self.imgui, self.io
        down = action != glfw.RELEASE
        io.add_key_event(imgui.Key.mod_ctrl, bool(mods & glfw.MOD_CONTROL))
        io.add_key_event(imgui.Key.mod_shift, bool(mods & glfw.MOD_SHIFT))
        io.add_key_event(imgui.Key.mod_alt, bool(mods & glfw.MOD_ALT))
        if key in self._keys:
            io.add_key_event(self._keys[key], down)

    def on_char(self, char: int) -> None:
        self.activate()
        if 0 < char < 0x10000:
            self.io.add_input_character(char)

    def on_cursor(self, x: float, y: float) -> None:
        """Cursor at window coordinates (x, y) (screen units, y down)."""
        self.activate()
        self.io.add_mouse_pos_event(float(x), float(y))

    def on_button(self, button: int, pressed: bool) -> None:
        self.activate()
        if 0 <= button < 5:
            self.io.add_mouse_button_event(button, bool(pressed))

    def on_scroll(self, dx: float, dy: float) -> None:
        self.activate()
        self.io.add_mouse_wheel_event(float(dx), float(dy))

    # -- frames -------------------------------------------------------------------------------------
    def new_frame(self) -> None:
        """Start an ImGui frame sized to the window (call the ``imgui.*`` widgets after it)."""
        self.activate()
        io = self.io
        ww, wh = self.window.size
        fw, fh = self.window.framebuffer_size
        io.display_size = self.imgui.ImVec2(max(ww, 1), max(wh, 1))
        io.display_framebuffer_scale = self.imgui.ImVec2(fw / ww if ww else 1.0, fh / wh if wh else 1.0)
        now = time.perf_counter()
        io.delta_time = max(now - self._last, 1e-4) if self._last is not None else 1 / 60
        self._last = now
        self.imgui.new_frame()

    def render(self, target=None) -> None:
        """End the frame and draw it into ``target`` (default: the window's screen framebuffer)."""
        imgui, ctx = self.imgui, self.ctx
        self.activate()
        imgui.render()
        draw = imgui.get_draw_data()
        self._update_textures()
        fw, fh = self.window.framebuffer_size
        if fw <= 0 or fh <= 0:
            return
        sx, sy = draw.framebuffer_scale.x, draw.framebuffer_scale.y
        ox, oy = draw.display_pos.x, draw.display_pos.y
        dw, dh = draw.display_size.x, draw.display_size.y
        target = target or ctx.screen
        target.use()
        target.viewport = (0, 0, fw, fh)
        L, R, T, B = ox, ox + dw, oy, oy + dh
        proj = np.array(
            [[2 / (R - L), 0, 0, 0], [0, 2 / (T - B), 0, 0], [0, 0, -1, 0], [(R + L) / (L - R), (T + B) / (B - T), 0, 1]],
            dtype="f4",
        )
        self.prog["u_proj"].write(proj.tobytes())
        self.prog["u_tex"].value = 0
        ctx.enable(ctx.BLEND)
        ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA, ctx.ONE, ctx.ONE_MINUS_SRC_ALPHA
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE)
        for cl in draw.cmd_lists:
            vsize = cl.vtx_buffer.size() * imgui.VERTEX_SIZE
            isize = cl.idx_buffer.size() * imgui.INDEX_SIZE
            if vsize > self.vbo.size:
                self.vbo.orphan(max(vsize, 2 * self.vbo.size))
            if isize > self.ibo.size:
                self.ibo.orphan(max(isize, 2 * self.ibo.size))
            self.vbo.write(ctypes.string_at(cl.vtx_buffer.data_address(), vsize))
            self.ibo.write(ctypes.string_at(cl.idx_buffer.data_address(), isize))
            for cmd in cl.cmd_buffer:
                x0, y0, x1, y1 = cmd.clip_rect.x, cmd.clip_rect.y, cmd.clip_rect.z, cmd.clip_rect.w
                x0, y0, x1, y1 = (x0 - ox) * sx, (y0 - oy) * sy, (x1 - ox) * sx, (y1 - oy) * sy
                if x1 <= x0 or y1 <= y0:
                    continue
                tex = self.textures.get(int(cmd.get_tex_id()))
                if tex is not None:
                    tex.use(0)
                target.scissor = (int(x0), int(fh - y1), int(x1 - x0), int(y1 - y0))
                # 32-bit indices: ImGui never splits a list by vertex offset (no RendererHasVtxOffset).
                self.vao.render(ctx.TRIANGLES, vertices=cmd.elem_count, first=cmd.idx_offset)
        target.scissor = None
        ctx.disable(ctx.BLEND)

    def _update_textures(self) -> None:
        imgui = self.imgui
        S = imgui.ImTextureStatus
        for tex in imgui.get_platform_io().textures:
            if tex.status == S.want_create or tex.status == S.want_updates:
                pixels = np.asarray(tex.get_pixels_array(), dtype=np.uint8)
                if tex.status == S.want_create or int(tex.tex_id) not in self.textures:
                    t = self.ctx.texture((tex.width, tex.height), 4, pixels.tobytes())
                    t.filter = (self.ctx.LINEAR, self.ctx.LINEAR)
                    t.repeat_x = t.repeat_y = False
                    tid = self._next_tex
                    self._next_tex += 1
                    self.textures[tid] = t
                    tex.set_tex_id(tid)
                else:
                    # Whole-texture rewrite: the atlas is small, and partial updates would need
                    # row-length unpacking that moderngl does not expose.
                    self.textures[int(tex.tex_id)].write(pixels.tobytes())
                tex.status = S.ok
            elif tex.status == S.want_destroy:
                t = self.textures.pop(int(tex.tex_id), None)
                if t is not None:
                    t.release()
                tex.set_tex_id(0)
                tex.status = S.destroyed

    def release(self) -> None:
        """Release the GL objects and the ImGui context (the window stays)."""
        if self.prog is None:
            return
        self.window.make_current()
        for t in self.textures.values():
            t.release()
        self.textures.clear()
        for obj in (self.vao, self.vbo, self.ibo, self.prog):
            obj.release()
        self.prog = None
        self.imgui.destroy_context(self.context)
