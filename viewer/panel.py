"""The imgui panel, generated from the parameter declarations.

`Panel.draw` only reads the current settings and returns what the user asked for as actions;
the session validates and applies them, so the panel never holds state the settings do not.
"""

from __future__ import annotations

from imgui_bundle import imgui

from viewer.actions import Action, ActionKind
from viewer.params import Color, Numbers, ParamSpec, specs
from viewer.scenes import SCENES
from viewer.session import Status, facet_choice
from viewer.settings import CameraParams, DisplayParams, Settings

ERROR_COLOR = imgui.ImVec4(0.95, 0.25, 0.22, 1.0)
MUTED = imgui.ImVec4(0.65, 0.67, 0.72, 1.0)
BUILDING_COLOR = NOTE_COLOR = imgui.ImVec4(0.95, 0.78, 0.30, 1.0)
PANEL_WIDTH = 330.0  # points; the 3D view takes the rest of the window
BACKGROUND = (0.18, 0.18, 0.19)
LABEL_WIDTH = 112.0  # points kept right of each widget for its label

HELP = (
    ("left drag", "orbit"),
    ("right / middle drag", "pan"),
    ("wheel", "zoom"),
    ("double-click", "re-frame the scene"),
    ("F", "facet / vertex normals"),
    ("W", "wireframe"),
    ("N", "normal vectors"),
    ("1-9", "scenes"),
    ("S", "screenshot (PNG + settings JSON)"),
    ("R", "reset camera"),
    ("H", "hide / show this panel"),
    ("Esc", "quit"),
)


class Panel:
    def __init__(self, ui_scale: float = 1.0):
        """`ui_scale`: the monitor's content scale (2 on a high-DPI screen) for sizes and fonts."""
        self.ui_scale = ui_scale
        self.width = PANEL_WIDTH * ui_scale
        style = imgui.get_style()
        if ui_scale != 1.0:
            style.scale_all_sizes(ui_scale)
            style.font_scale_dpi = ui_scale
        # The panel's background is one opaque fill (clear_background), not imgui's blended
        # window quad: on a software rasterizer that more than halves what the background costs.
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(*BACKGROUND, 0.0))
        self.item_rects: dict[str, tuple[tuple[float, float], tuple[float, float]]] = {}
        """Screen rectangles of the widgets drawn last frame, by 'section.key' (tests click them)."""

    def clear_background(self, gui, framebuffer_size: tuple[int, int], framebuffer_scale: float = 1.0) -> None:
        """Fill the panel's column of the bound framebuffer with the panel color (`gui`: the
        ImguiRenderer)."""
        gui.fill((0, 0, int(round(self.width * framebuffer_scale)), framebuffer_size[1]), BACKGROUND)

    def draw(self, settings: Settings, status: Status, height: float) -> list[Action]:
        actions: list[Action] = []
        self.item_rects = {}
        imgui.set_next_window_pos((0.0, 0.0))
        imgui.set_next_window_size((self.width, height))
        flags = imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize | imgui.WindowFlags_.no_collapse
        imgui.begin("tessera", None, flags)

        imgui.push_item_width(-LABEL_WIDTH * self.ui_scale)
        names = list(SCENES)
        labels = [f"{i + 1}  {n}" for i, n in enumerate(names)]
        changed, index = imgui.combo("scene", names.index(settings.scene), labels)
        if changed:
            actions.append(Action(ActionKind.SCENE, value=names[index]))
        imgui.text_colored(MUTED, SCENES[settings.scene].title)
        if status.building:
            imgui.text_colored(BUILDING_COLOR, status.building)
        for color, text in ((ERROR_COLOR, status.error), (NOTE_COLOR, status.note)):
            if text:
                imgui.push_text_wrap_pos(self.width - 12 * self.ui_scale)
                imgui.text_colored(color, text)
                imgui.pop_text_wrap_pos()

        if imgui.collapsing_header(f"{settings.scene} parameters", imgui.TreeNodeFlags_.default_open):
            actions += self._section(settings.scene, settings.params)
            scene = SCENES[settings.scene]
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

        if imgui.collapsing_header("display", imgui.TreeNodeFlags_.default_open):
            facet = facet_choice(settings)
            if facet is not None:
                clicked, _ = imgui.checkbox("facet normals (F)", facet)
                self._remember("display.facet_normals")
                imgui.set_item_tooltip("Facet normals instead of smooth vertex normals")
                if clicked:
                    actions.append(Action(ActionKind.TOGGLE_FACET))
            actions += self._section("display", settings.display, DisplayParams)

        if imgui.collapsing_header("camera"):
            actions += self._section("camera", settings.camera, CameraParams)
        if imgui.button("Reset camera (R)"):
            actions.append(Action(ActionKind.RESET_CAMERA))
        imgui.same_line()
        if imgui.button("Screenshot (S)"):
            actions.append(Action(ActionKind.SCREENSHOT))
        self._remember("screenshot")
        if status.screenshot:
            imgui.text_colored(MUTED, f"saved {status.screenshot}")

        if imgui.collapsing_header("stats", imgui.TreeNodeFlags_.default_open):
            fps = 1000.0 / status.frame_ms if status.frame_ms > 0 else 0.0
            imgui.text(f"frame {status.frame_ms:.2f} ms  ({fps:.0f} fps)")
            for key, value in status.stats.items():
                imgui.text(f"{key}: {value}")
            imgui.text_colored(MUTED, status.renderer)

        if imgui.collapsing_header("help"):
            for keys, what in HELP:
                imgui.text(f"{keys:<20} {what}")
        imgui.pop_item_width()
        imgui.end()
        return actions

    def _section(self, section: str, obj, cls: type | None = None) -> list[Action]:
        all_specs = specs(cls or type(obj))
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
            if spec.is_list:
                changed, new = _list_widget(spec, section, value)
            elif hint is not None and spec.type is int:
                top, text = hint
                changed, new = imgui.slider_int(f"{spec.name}##{section}", value, int(spec.min),
                                                max(int(top), int(spec.min)), "%d  " + text.replace("%", "%%"))
            else:
                changed, new = _widget(spec, f"{spec.name}##{section}", value)
            self._remember(f"{section}.{spec.name}")
            if spec.help:
                imgui.set_item_tooltip(spec.help)
            if changed and new != value:
                actions.append(Action(ActionKind.SET, section, spec.name, new))
        return actions

    def _remember(self, key: str) -> None:
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.item_rects[key] = ((lo.x, lo.y), (hi.x, hi.y))


def _list_widget(spec: ParamSpec, section: str, value: tuple):
    """A collapsible list: one slider per number, or one x, y pair per point."""
    opened = imgui.tree_node(f"{section}.{spec.name}", f"{spec.name} ({len(value)})")
    if not opened:
        return False, value
    changed, new = False, list(value)
    lo, hi = float(spec.min), float(spec.max)
    for i, item in enumerate(value):
        if spec.type == Numbers:
            c, v = imgui.slider_float(f"[{i}]##{section}.{spec.name}", item, lo, hi, "%.3g")
        else:
            c, xy = imgui.drag_float2(f"[{i}]##{section}.{spec.name}", list(item), 0.01, lo, hi, "%.3f")
            v = (float(xy[0]), float(xy[1]))
        if c:
            changed, new[i] = True, v
    imgui.tree_pop()
    return changed, tuple(new)


def _widget(spec: ParamSpec, label: str, value):
    """The widget a parameter's metadata calls for; returns (changed, new value)."""
    if spec.type is bool:
        return imgui.checkbox(label, value)
    if spec.choices:
        items = [str(c) for c in spec.choices]
        changed, index = imgui.combo(label, spec.choices.index(value), items)
        return changed, spec.choices[index]
    if spec.type == Color:
        changed, rgb = imgui.color_edit3(label, list(value))
        return changed, tuple(float(c) for c in rgb)
    if spec.type is int:
        if spec.max - spec.min > 100_000:  # a slider cannot resolve it (and imgui caps slider ranges)
            changed, v = imgui.input_int(label, value)
            return changed, min(max(v, int(spec.min)), int(spec.max))
        return imgui.slider_int(label, value, int(spec.min), int(spec.max))
    if spec.type is float:
        return imgui.slider_float(label, value, float(spec.min), float(spec.max), "%.3g")
    imgui.text(f"{label.split('##')[0]}: {value}")
    return False, value
