"""The imgui panel, generated from the parameter declarations.

`Panel.draw` only reads the current settings and returns what the user asked for as actions;
the session validates and applies them, so the panel never holds state the settings do not.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from imgui_bundle import imgui

from viewer.actions import Action, ActionKind
from viewer.params import Color, ParamSpec, specs
from viewer.scenes import SCENES
from viewer.selection import KINDS
from viewer.status import Status
from viewer.settings import CameraParams, DisplayParams, Settings
from viewer.chart_panel import draw_chart
from viewer.lesson_panel import LessonPanel
from viewer.tree_panel import TreePanel
from viewer.implicit_panel import ImplicitPanel
from viewer.widgets import list_widget, load_font, preset_params, status_has_mesh, widget, wrapped

ERROR_COLOR = imgui.ImVec4(0.95, 0.25, 0.22, 1.0)
MUTED = imgui.ImVec4(0.65, 0.67, 0.72, 1.0)
SELECTED_COLOR = imgui.ImVec4(1.0, 0.85, 0.10, 1.0)  # the selection's highlight in the view (selection.HIGHLIGHT)
BUILDING_COLOR = NOTE_COLOR = imgui.ImVec4(0.95, 0.78, 0.30, 1.0)
PANEL_WIDTH = 330.0  # points, at first; the user drags the panel's right edge (MIN..MAX_WIDTH)
MIN_WIDTH, MAX_WIDTH = 240.0, 900.0
STATUS_LINES = 4  # lines at the bottom for building, errors, notes, the saved screenshot
# mesh-only display toggles: a 2D scene (the curve editor) draws no triangles to apply them to
MESH_DISPLAY = ("wireframe", "wire_width", "normal_vectors", "normal_length", "strip_colors")
QUANTITY_DISPLAY = ("quantity", "colormap", "color_range", "clip_percent")  # shown for a mesh that has quantities
BACKGROUND = (0.18, 0.18, 0.19)
LABEL_WIDTH = 112.0  # points kept right of each widget for its label

DIALOG_TOOLS = ("zenity", "matedialog", "qarma", "kdialog")  # what portable-file-dialogs runs on Linux


def file_dialog_available() -> bool:
    """Whether an "Open..." button can show a native file dialog: always on Windows and macOS; on
    Linux only with one of DIALOG_TOOLS installed (without one the button is hidden: no dialog
    that never comes, and nothing that blocks the frame)."""
    return sys.platform in ("win32", "darwin") or any(shutil.which(tool) for tool in DIALOG_TOOLS)


HELP = (
    ("left drag", "orbit"),
    ("right / middle drag", "pan"),
    ("wheel", "zoom"),
    ("double-click", "re-frame the scene"),
    ("F", "facet / smooth normals"),
    ("W", "wireframe"),
    ("N", "normal vectors"),
    (f"1-{min(len(SCENES), 9)}" if len(SCENES) > 1 else "1", "scenes (the first nine; all in the scene combo)"),
    ("S", "screenshot (PNG + settings JSON)"),
    ("R", "reset camera"),
    ("H", "hide / show this panel"),
    ("P", "picking: hover shows, click selects a face, vertex or edge (inspect)"),
    ("Page Down / Up", "guided tour: the next / previous preset (learn); while it is on, N / P too"),
    ("Esc", "close a popup, cancel a drag; else quit"),
)


class Panel:
    def __init__(self, ui_scale: float = 1.0):
        """`ui_scale`: the monitor's content scale (2 on a high-DPI screen) for sizes and fonts."""
        self.ui_scale = ui_scale
        self.width = PANEL_WIDTH * ui_scale
        """The panel's width in points; the user resizes it (the window remembers it: set_width)."""
        load_font()
        style = imgui.get_style()
        if ui_scale != 1.0:
            style.scale_all_sizes(ui_scale)
            style.font_scale_dpi = ui_scale
        # popups and tooltips opaque (not see-through over the widgets behind), and a slider's
        # grab a thin translucent bar, so the value it is drawn over stays readable
        for col in (imgui.Col_.popup_bg, imgui.Col_.child_bg):
            c = style.color_(col)
            style.set_color_(col, imgui.ImVec4(c.x, c.y, c.z, 1.0 if col == imgui.Col_.popup_bg else 0.0))
        style.set_color_(imgui.Col_.slider_grab, imgui.ImVec4(0.45, 0.62, 0.95, 0.55))
        style.set_color_(imgui.Col_.slider_grab_active, imgui.ImVec4(0.55, 0.72, 1.0, 0.7))
        style.grab_min_size = 6.0 * ui_scale
        # The panel's background is one opaque fill (clear_background), not imgui's blended
        # window quad: on a software rasterizer that more than halves what the background costs.
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(*BACKGROUND, 0.0))
        self.item_rects: dict[str, tuple[tuple[float, float], tuple[float, float]]] = {}
        """Screen rectangles of the widgets drawn last frame, by 'section.key' (tests click them)."""
        self.path_text: dict[str, str] = {}
        """What is typed in each path field ('section.key'), until Enter opens it: the text being
        edited is the panel's, not a setting."""
        self._recent: list[str] = []
        self._inspect_was_on = False
        self.lesson = LessonPanel(self._remember, ui_scale)  # the scene's lesson, questions and tour
        self.tree = TreePanel(self._remember)  # the scene graph's tree, node editor and gizmo choice
        self.csg = ImplicitPanel(self._remember)  # the implicit scene's CSG tree editor
        self._quantities: tuple[str, ...] = ("none",)
        self.inspect_text: list[str] = []
        """The lines the inspect section showed last frame (tests read them)."""
        self.can_open_dialog = file_dialog_available()
        self._dialog = None  # the open file dialog (portable-file-dialogs runs it in its own process)
        self._dialog_key = ""

    def set_width(self, width: float | None) -> None:
        """A width remembered from an earlier run (points at a content scale of 1), within the
        limits the panel can be dragged to."""
        if width is not None:
            self.width = min(max(width, MIN_WIDTH), MAX_WIDTH) * self.ui_scale

    def clear_background(self, gui, framebuffer_size: tuple[int, int], framebuffer_scale: float = 1.0) -> None:
        """Fill the panel's column of the bound framebuffer with the panel color (`gui`: the
        ImguiRenderer)."""
        gui.fill((0, 0, int(round(self.width * framebuffer_scale)), framebuffer_size[1]), BACKGROUND)

    def draw(self, settings: Settings, status: Status, height: float) -> list[Action]:
        actions: list[Action] = []
        self.item_rects = {}
        self._recent = status.recent_files
        s = self.ui_scale
        imgui.set_next_window_pos((0.0, 0.0))
        # the height follows the window; the width is the user's (the right edge drags)
        imgui.set_next_window_size_constraints((MIN_WIDTH * s, height), (MAX_WIDTH * s, height))
        imgui.set_next_window_size((self.width, height))
        flags = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_scrollbar
        imgui.begin("tessera", None, flags)
        self.width = imgui.get_window_width()

        # everything but the status area scrolls; the status area keeps its place and height, so
        # a message appearing never moves a widget (not mid-drag either)
        line = imgui.get_text_line_height_with_spacing()
        style = imgui.get_style()
        status_height = (STATUS_LINES * line + imgui.get_frame_height() + style.item_spacing.y * 2
                         + style.window_padding.y)
        imgui.begin_child("controls", (0.0, -status_height))
        imgui.push_item_width(-LABEL_WIDTH * s)
        names = list(SCENES)
        labels = [f"{i + 1}  {n}" for i, n in enumerate(names)]
        changed, index = imgui.combo("scene", names.index(settings.scene), labels)
        if changed:
            actions.append(Action(ActionKind.SCENE, value=names[index]))
        wrapped(MUTED, SCENES[settings.scene].title)
        actions += self.lesson.draw(settings.scene, settings.params, status.tour, self.width)

        if imgui.collapsing_header(f"{settings.scene} parameters", imgui.TreeNodeFlags_.default_open):
            scene = SCENES[settings.scene]
            actions += self._presets(settings)
            actions += self._section(settings.scene, settings.params)
            for label in scene.buttons(settings.params):
                if imgui.button(f"{label}##{settings.scene}.press"):
                    actions.append(Action(ActionKind.PRESS, value=label))
                self._remember(f"{settings.scene}.press.{label}")
            if any(sp.name == "seed" for sp in specs(type(settings.params))):
                if imgui.button("randomize seed"):
                    actions.append(Action(ActionKind.RANDOMIZE_SEED))
            if scene.point_editing:
                if imgui.button("add point"):
                    actions.append(Action(ActionKind.ADD_POINT))
                self._remember(f"{settings.scene}.add_point")
                imgui.same_line()
                if imgui.button("remove point"):
                    actions.append(Action(ActionKind.REMOVE_POINT))
                imgui.text_colored(MUTED, "drag the points in the view")
            actions += self.tree.draw(status.tree, settings.params)
            actions += self.csg.draw(settings.scene, settings.params)

        display_open = imgui.collapsing_header("display", imgui.TreeNodeFlags_.default_open)
        self._remember("header:display")
        if display_open:
            hidden = MESH_DISPLAY if SCENES[settings.scene].point_editing else ()
            if not status.quantities:
                hidden += QUANTITY_DISPLAY
            elif settings.display.quantity == "none" and not status.colored:
                hidden += QUANTITY_DISPLAY[1:]  # how to colour, once something is coloured
            self._quantities = ("none", *status.quantities)
            actions += self._section("display", settings.display, DisplayParams, hidden)

        self.inspect_text = []
        if not SCENES[settings.scene].point_editing:
            if status.inspect.on != self._inspect_was_on:  # P opens the section (and closes it)
                imgui.set_next_item_open(status.inspect.on, imgui.Cond_.always)
                self._inspect_was_on = status.inspect.on
            if imgui.collapsing_header("inspect"):
                actions += self._inspect(status.inspect)
        if imgui.collapsing_header("camera"):
            actions += self._section("camera", settings.camera, CameraParams)
        draw_chart(status.chart, self.ui_scale, self._remember)
        if imgui.collapsing_header("stats", imgui.TreeNodeFlags_.default_open):
            fps = 1000.0 / status.frame_ms if status.frame_ms > 0 else 0.0
            imgui.text(f"frame {status.frame_ms:.2f} ms  ({fps:.0f} fps)")
            for key, value in status.stats.items():
                imgui.text_wrapped(f"{key}: {value}")
            wrapped(MUTED, status.renderer)

        if imgui.collapsing_header("help"):
            if imgui.begin_table("help", 2, imgui.TableFlags_.sizing_fixed_fit):
                for keys, what in HELP:
                    imgui.table_next_row()
                    imgui.table_next_column()
                    imgui.text(keys)
                    imgui.table_next_column()
                    imgui.text_wrapped(what)
                imgui.end_table()
        imgui.pop_item_width()
        imgui.end_child()
        actions += self._footer(status)
        imgui.end()
        return actions

    def _inspect(self, inspect) -> list[Action]:
        """Picking: on/off (P), what it picks, and what is under the pointer and selected."""
        actions = []
        if imgui.checkbox("picking (P)##inspect.on", inspect.on)[0]:
            actions.append(Action(ActionKind.TOGGLE_PICKING))
        self._remember("inspect.on")
        imgui.set_item_tooltip("Hover shows, a click selects the face, vertex or edge under the pointer")
        changed, index = imgui.combo("pick##inspect.kind", KINDS.index(inspect.kind), list(KINDS))
        if changed:
            actions.append(Action(ActionKind.PICK_KIND, value=KINDS[index]))
        self._remember("inspect.kind")
        if status_has_mesh(self._quantities):
            if imgui.button("Export OBJ##inspect.export"):
                actions.append(Action(ActionKind.EXPORT))
            self._remember("inspect.export")
            imgui.set_item_tooltip("The mesh on screen as an .obj file (quads kept), into the screenshot folder")
        for title, pick, color in (("selected", inspect.selected, SELECTED_COLOR), ("under the pointer", inspect.hover, MUTED)):
            if pick is None:
                continue
            imgui.text_colored(color, title)
            for text in pick.lines():
                imgui.text_wrapped(text)
                self.inspect_text.append(text)
        if inspect.selected is not None:
            if imgui.button("clear selection##inspect.clear"):
                actions.append(Action(ActionKind.CLEAR_SELECTION))
            self._remember("inspect.clear")
        elif inspect.on:
            imgui.text_colored(MUTED, "click the mesh to select")
        return actions

    def _footer(self, status: Status) -> list[Action]:
        """The buttons, then progress, errors, notes and the saved screenshot, wrapped, in a fixed
        area at the bottom (it scrolls if a long error needs more than its lines)."""
        actions = []
        imgui.separator()
        if imgui.button("Reset camera (R)"):
            actions.append(Action(ActionKind.RESET_CAMERA))
        imgui.same_line()
        if imgui.button("Screenshot (S)"):
            actions.append(Action(ActionKind.SCREENSHOT))
        self._remember("screenshot")
        imgui.begin_child("status", (0.0, 0.0))
        lines = [(BUILDING_COLOR, status.building), (ERROR_COLOR, status.error), (NOTE_COLOR, status.note),
                 (MUTED, f"saved {status.screenshot}" if status.screenshot else None)]
        for color, text in lines:
            if text:
                wrapped(color, text)
        imgui.end_child()
        self._remember("status")
        return actions

    def _section(self, section: str, obj, cls: type | None = None, hidden: tuple[str, ...] = ()) -> list[Action]:
        """The widgets of the parameters that apply (`hidden`: ones the scene has no use for)."""
        all_specs = [s for s in specs(cls or type(obj)) if s.name not in hidden and s.applies(obj)]
        colors = [s for s in all_specs if s.type == Color]
        if len(colors) < 2:
            return self._widgets(section, obj, all_specs)
        # several colors (terrain) go into one folded node: rarely edited, and cheaper folded
        actions = self._widgets(section, obj, [s for s in all_specs if s.type != Color])
        if imgui.tree_node(f"{section}.colors", "colors"):
            actions += self._widgets(section, obj, colors)
            imgui.tree_pop()
        return actions

    def _widgets(self, section: str, obj, spec_list) -> list[Action]:
        actions = []
        scene = SCENES.get(section)
        for spec in spec_list:
            value = getattr(obj, spec.name)
            # a scene may narrow an integer slider and label its value (subdivision: the level
            # stops at the face budget and shows the face count)
            hint = scene.slider(obj, spec.name) if scene is not None else None
            label = f"{spec.label}##{section}.{spec.name}"
            if spec.path and spec.names:  # remembers its own rectangles and tooltips
                changed, new = self._file_chooser(section, spec, label, value)
                if changed:
                    actions.append(Action(ActionKind.SET, section, spec.name, new))
                continue
            if spec.is_list:
                changed, new = list_widget(spec, section, value)
            elif section == "display" and spec.name == "quantity":
                # the quantities of the mesh on screen, not every name a settings file may give
                names = self._quantities if value in self._quantities else (*self._quantities, value)
                changed, index = imgui.combo(label, names.index(value), list(names))
                new = names[index]
            elif spec.name == "normals" and spec.choices and "facet" in spec.choices:
                # the one control of the facet / smooth choice; F toggles the same setting
                changed, new = self._normals(section, spec, value)
            elif hint is not None and spec.type is int:
                top, text = hint
                changed, new = imgui.slider_int(label, value, int(spec.min),
                                                max(int(top), int(spec.min)), "%d  " + text.replace("%", "%%"))
            else:
                changed, new = widget(spec, label, value)
            self._remember(f"{section}.{spec.name}")
            if spec.help:
                imgui.set_item_tooltip(spec.help)
            if changed and new != value:
                actions.append(Action(ActionKind.SET, section, spec.name, new))
        return actions

    def _presets(self, settings: Settings) -> list[Action]:
        """A combo of the scene's presets (the gallery's pictures); it shows the one the current
        settings are, if any. Choosing one is a PRESET action: the session applies it."""
        names = [n for n in SCENES[settings.scene].presets if n != "default"]
        if not names:
            return []
        current = next((n for n in names if preset_params(settings.scene, n) == settings.params), "")
        actions = []
        if imgui.begin_combo(f"preset##{settings.scene}.preset", current or "choose..."):
            for name in names:
                if imgui.selectable(f"{name}##preset.{name}", name == current)[0]:
                    actions.append(Action(ActionKind.PRESET, value=name))
                self._remember(f"{settings.scene}.preset={name}")
            imgui.end_combo()
        self._remember(f"{settings.scene}.preset")
        imgui.set_item_tooltip("The scene's presets, as the gallery shows them (the camera stays)")
        return actions

    def _file_chooser(self, section: str, spec: ParamSpec, label: str, value: str) -> tuple[bool, str]:
        """A file parameter with built-in names (subdivision.mesh): a combo of the names and the
        recently opened files (most recent first), and below it a path field that opens any file
        on Enter."""
        key = f"{section}.{spec.name}"
        new = value
        preview = value if value in spec.names else Path(value).name
        if imgui.begin_combo(label, preview, imgui.ComboFlags_.height_large):  # no scrolling for ~20
            for name in spec.names:
                if imgui.selectable(f"{name}##{key}={name}", name == value)[0]:
                    new = name
                self._remember(f"{key}={name}")
            if self._recent:
                imgui.separator_text("recent files")
                for i, path in enumerate(self._recent):
                    if imgui.selectable(f"{Path(path).name}##{key}.recent{i}", path == value)[0]:
                        new = path
                    imgui.set_item_tooltip(path)
                    self._remember(f"{key}.recent{i}")
            imgui.end_combo()
        self._remember(key)
        if spec.help:
            imgui.set_item_tooltip(spec.help)
        text = self.path_text.get(key, "")
        field = "##" if self.can_open_dialog else "open file##"  # the button takes the label's place
        entered, text = imgui.input_text_with_hint(f"{field}{key}.path", "path/to/mesh.obj, Enter opens",
                                                   text, imgui.InputTextFlags_.enter_returns_true)
        self.path_text[key] = text
        self._remember(f"{key}.path")
        imgui.set_item_tooltip("The path of any .obj file; Enter opens it (a relative path: from the "
                               "folder tessera started in)")
        if entered and text.strip():
            new = os.path.abspath(os.path.expanduser(text.strip()))
            self.path_text[key] = ""
        if self.can_open_dialog:
            imgui.same_line()
            if imgui.button(f"Open...##{key}.open") and self._dialog is None:
                from imgui_bundle import portable_file_dialogs as pfd

                self._dialog = pfd.open_file("Open a mesh", "", ["OBJ files (.obj)", "*.obj", "All files", "*"])
                self._dialog_key = key
            self._remember(f"{key}.open")
        if self._dialog is not None and self._dialog_key == key and self._dialog.ready(0):  # never waits
            chosen, self._dialog = self._dialog.result(), None
            if chosen:
                new = chosen[0]
        return new != value, new

    def _normals(self, section: str, spec: ParamSpec, value: str) -> tuple[bool, str]:
        """Radio buttons, one per choice, on one line; the facet one is also 'display.facet_normals'."""
        imgui.begin_group()
        imgui.align_text_to_frame_padding()
        imgui.text(f"{spec.label} (F)")
        new = value
        for choice in spec.choices:
            imgui.same_line()
            if imgui.radio_button(f"{choice}##{section}.{spec.name}", value == choice):
                new = choice
            if choice == "facet":
                self._remember("display.facet_normals")
        imgui.end_group()
        return new != value, new

    def _remember(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.item_rects[key] = ((lo.x, lo.y), (hi.x, hi.y))
