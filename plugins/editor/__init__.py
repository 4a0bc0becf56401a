"""``facs-engine edit``: the paper's four-view interactive lattice editor (§1.1), one concept a module.

GL-free (unit-tested without a display):

* :mod:`.document` -- the face file as a ruamel round-trip tree, undo/redo, validation, atomic saving;
* :mod:`.session` -- the edit session: selection, tools as edits, the rig kept in step (only the
  muscles whose block holds an edited point are recompiled);
* :mod:`.picking` -- rays and nearest points in each view (pure numpy);
* :mod:`.layout` -- the four views' rectangles, splitter and maximised view, and their cameras.

With a window (moderngl, glfw, imgui-bundle):

* :mod:`.overlay` -- the lattice, selection, muscles and landmarks drawn over the shaded views;
* :mod:`.panels` -- the ImGui tool windows (lattice, components, muscles, landmarks, problems);
* :mod:`.app` -- :class:`Editor`, the window, its input and the scripting API the tests use;
* :mod:`.gallery` -- the README's screenshots.
"""
