"""The Manifold tab in the 3D viewport's sidebar (N panel).

Panels only lay out; what they show is computed by the plain functions above
them (``topology_rows``, ``solid_rows``, ``check_rows``; a feature's inputs come from
``node_inputs.shown``),
which tests call directly, since a real UILayout exists only in a window.
"""

import textwrap

import bpy

from ..services import build, display, live, print_checks
from ..model import features, print_settings, rim_curve, sculpture, sweep_curve
from ..bl import node_inputs, units
from ..core.checks import CHECKING
from ..core.referee import UNCHECKED
from ..core.refereeing import CONFIRMED
from ..core.reports import size_text
from ..assembly.symmetry import ORDERED
from ..generators import KINDS
from ..operators.add_feature import OPERATORS as ADD_OPERATORS, curve_rim, curve_sweep
from ..operators import printable
from ..operators.export import OPERATORS as EXPORT_OPERATORS
from ..operators.sculpt import active_sculpture
from ..operators.surgery import draw_entries as surgery_entries
from .. import names

SIDES = {1: "One-sided", 2: "Two-sided"}
WRAP = 40  # characters per line of long messages; a sidebar label does not wrap


def _count(n):
    return f"{n:,}"


def topology_rows(report):
    """(label, value) rows of the control mesh's topology."""
    return [("Borders", _count(report.borders)),
            ("Sided", SIDES[report.sides]),
            ("Euler Characteristic χ", str(report.euler)),
            ("Genus", str(report.genus)),
            ("Components", _count(report.components)),
            ("Faces", _count(report.faces))]


def solid_rows(report):
    """(label, value) rows of the solid's topology; none before a solid exists."""
    solid = report.solid
    if solid is None:
        return []
    genus = str(solid.genus)
    if solid.expected_genus not in (None, solid.genus):
        genus += f" (expected {solid.expected_genus})"
    return [("Faces", _count(solid.faces)), ("Vertices", _count(solid.vertices)),
            ("Shells", _count(solid.shells)), ("Genus", genus)]


def rim_rows(report, scene):
    """(number, length, icon) of each border loop (rim), its length in the
    scene's units."""
    return [(k, units.length(scene, length), display.rim_icon(k))
            for k, length in enumerate(report.border_lengths, start=1)]


def _found(count, things):
    """(value, icon) of a check that counts bad things; ``None`` means not run."""
    if count is None:
        return "Not checked", "NONE"
    return (f"{count:,} {things}", "ERROR") if count else ("None", "CHECKMARK")


def referee_row(solid, asking):
    """(label, value, icon) of manifold3d's verdict on our proof's; ``asking``:
    it is being asked now."""
    status = solid.manifold
    if status is None:
        value = "Not asked", "QUESTION"  # a report from before manifold3d refereed
    elif solid.disagreement:
        value = "Disagrees: nothing is exported", "ERROR"
    elif status == CHECKING:
        value = ("Checking…", "TIME") if asking else ("Not answered: build again", "QUESTION")
    elif status == UNCHECKED:
        value = "Not installed: nothing is exported", "ERROR"
    elif status == CONFIRMED:
        value = "Confirms" if solid.valid else "Confirms it is closed", "CHECKMARK"
    else:
        value = f"Rejects ({status}), as ours", "ERROR"
    return ("manifold3d", *value)


def check_rows(report, mm_per_unit, current=True, asking=False):
    """(label, value, icon) rows of the print checks, lengths in millimetres;
    a report that is not ``current`` (of an older build) says nothing of what
    is printable now; ``asking``: manifold3d is being asked."""
    solid = report.solid
    if solid is None or not solid.checked:
        return []
    pending = solid.pending
    if not current:
        printable = ("Printable", "Not checked", "QUESTION")
    elif pending:
        printable = ("Printable", "Checking…", "TIME")
    else:
        printable = ("Printable", "Yes", "CHECKMARK") if solid.valid else \
            ("Printable", "No", "ERROR")
    return [
        printable,
        referee_row(solid, asking),
        ("Size", units.print_size(solid.bbox, mm_per_unit), "NONE"),
        ("Volume", units.print_volume(solid.volume, mm_per_unit), "NONE"),
        ("Minimum Wall",
         f"{solid.min_wall * mm_per_unit:.2f} of {solid.min_wall_target * mm_per_unit:.2f} mm",
         "NONE"),
        ("Folds", *_found(solid.folds, "faces")),
        ("Self-Intersections", *(("Checking…", "TIME") if pending else
                                 _found(solid.self_intersections, "pairs"))),
    ]


#: a finding's severity as an icon
SEVERITY_ICONS = {"error": "CANCEL", "warning": "ERROR"}


def _mm(value, unit="mm"):
    return "None found" if value is None else f"{value:.2f} {unit}"


def modelled_size(report, mm_per_unit, fit_mm=None):
    """The print size as modelled, before a print check poses the piece: the
    solid's box at the sculpture's scale, or fitted to ``fit_mm``."""
    low, high = report.solid.bbox
    size = [mm_per_unit * (b - a) for a, b in zip(low, high)]
    k = fit_mm / max(size) if fit_mm and max(size) > 0 else 1.0
    return size_text([k * v for v in size])


def support_volume_text(volume_mm3):
    """The support columns' volume as the panel says it (a report kept before
    the volume was measured has none)."""
    return "Not measured: run again" if volume_mm3 is None else f"{volume_mm3:.0f} mm³"


def print_rows(report):
    """(label, value, icon) rows of a print check's figures, in millimetres."""
    stable = ("Yes", "CHECKMARK") if report.stable else ("No", "ERROR")
    return [("Pose", report.pose_mode.title(), "NONE"),
            ("Print size", report.size_text(), "NONE"),
            ("Support area", f"{report.support_area_mm2:.1f} mm²", "NONE"),
            ("Support volume", support_volume_text(report.support_volume_mm3), "NONE"),
            ("Stable", *stable),
            ("Narrowest gap", _mm(report.min_gap_mm), "NONE"),
            ("Narrowest bore", _mm(report.min_bore_mm), "NONE")]


def _rows(layout, rows):
    col = layout.column(align=True)
    for label, value, *icon in rows:
        split = col.split(factor=0.5)
        split.label(text=label, icon=icon[0] if icon else "NONE")
        split.label(text=value)


def _message(layout, text, icon):
    col = layout.column(align=True)
    for i, line in enumerate(textwrap.wrap(text, WRAP) or [""]):
        col.label(text=line, icon=icon if i == 0 else "BLANK1")


def _draw_rim_curve(layout, obj):
    """The rim's curve: edit it, what keeps the rim from following it."""
    row = layout.row(align=True)
    if rim_curve.curve_data(obj) is None:
        row.operator("object.manifold_edit_rim_curve", text="Make Curve", icon="CURVE_DATA")
        return
    row.operator("object.manifold_edit_rim_curve", text="Edit Curve", icon="EDITMODE_HLT")
    row.operator("object.manifold_free_rim_curve", text="", icon="UNLINKED")
    found = features.problems(obj)
    for text in found:
        _message(layout, text.removeprefix(f"{obj.name}: "), "ERROR")
    if found:
        layout.operator("object.manifold_snap_rim_curve", icon="SNAP_ON")


def _draw_sweep_curve(layout, obj):
    """The sweep's curve: edit it, and what keeps the sweep from following it."""
    layout.operator("object.manifold_edit_sweep_curve", text="Edit Curve", icon="EDITMODE_HLT")
    for text in features.problems(obj):
        _message(layout, text.removeprefix(f"{obj.name}: "), "ERROR")


class SidebarPanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Manifold"


class SculpturePanel(SidebarPanel):
    """A panel about the active sculpture, shown only when there is one."""

    @classmethod
    def poll(cls, context):
        return active_sculpture(context) is not None


class VIEW3D_PT_manifold_features(SidebarPanel, bpy.types.Panel):
    bl_label = "Features"

    def draw(self, context):
        layout = self.layout
        grid = layout.grid_flow(columns=2, even_columns=True, align=True)
        for kind, op in zip(KINDS.values(), ADD_OPERATORS):
            grid.operator(op.bl_idname, text=kind.label, icon=kind.icon)
        # a rim's or sweep's curve, active or in Edit Mode, shows its feature
        obj = curve_rim(context) or curve_sweep(context) or context.active_object
        kind = features.kind_of(obj)
        if kind is None:
            layout.label(text="Select a feature to edit it", icon="INFO")
            return
        box = layout.box()
        box.label(text=obj.name, icon=kind.icon)
        if rim_curve.has_curve(kind):
            _draw_rim_curve(box, obj)
        if sweep_curve.has_curve(kind):
            _draw_sweep_curve(box, obj)
        col = box.column()
        col.use_property_split = True
        col.use_property_decorate = False
        modifier = features.modifier(obj)
        for label, struct, prop in node_inputs.shown(modifier):
            col.prop(struct, prop, text=label)
        if sculpture.of_object(obj) is None:
            box.label(text="Not in a sculpture: New Sculpture takes it in", icon="INFO")


class VIEW3D_PT_manifold_sculpture(SidebarPanel, bpy.types.Panel):
    bl_label = "Sculpture"

    def draw(self, context):
        layout = self.layout
        layout.operator("object.manifold_sculpture_new", icon="COLLECTION_NEW")
        if printable.can_make_printable(context.active_object):
            layout.operator("object.manifold_make_printable", icon="MOD_SOLIDIFY")
        coll = active_sculpture(context)
        if coll is None:
            layout.label(text="Select a sculpture's object", icon="INFO")
            return
        s = sculpture.settings(coll)
        layout.label(text=coll.name, icon="OUTLINER_COLLECTION")
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(s, "connector")
        col = layout.column()
        col.prop(s, "symmetry")
        row = col.row()
        row.active = s.symmetry in ORDERED
        row.prop(s, "symmetry_order")
        col = layout.column()
        col.prop(s, "levels")
        col.prop(s, "thickness_mm")
        col.prop(s, "mm_per_unit")
        col = layout.column(heading="Options")
        col.prop(s, "even")
        col.prop(s, "keep_corners")
        col.prop(s, "weld_features")
        row = layout.row(heading="Live")
        row.active = live.enabled()
        row.prop(s, "live", text="Rebuild on Change")
        row = layout.row()
        row.active = live.enabled() and s.live
        row.prop(s, "live_levels")
        if not live.enabled():
            layout.label(text="Live rebuild is off in the preferences", icon="INFO")
        row = layout.row()
        row.scale_y = 1.4
        row.operator("object.manifold_build", icon="MOD_SOLIDIFY")
        row = layout.row()
        row.operator("object.manifold_jitter", icon="RNDCURVE")
        row.operator("object.manifold_grade", icon="FORCE_VORTEX")
        if s.last_error:
            box = layout.box()
            box.alert = True
            _message(box, s.last_error, "ERROR")
        elif s.last_report:
            layout.label(text=f"Last build: {s.last_build_ms:,.0f} ms", icon="TIME")
            for warning in sculpture.report_of(coll).warnings:
                _message(layout.box(), warning, "ERROR")


class VIEW3D_PT_manifold_connect(SculpturePanel, bpy.types.Panel):
    bl_label = "Connect"

    def draw(self, context):
        layout = self.layout
        col = layout.column(align=True)
        edit = context.edit_object
        if edit is not None and sculpture.is_connector(edit):
            col.operator("object.manifold_anchor_selected", icon="PINNED")
            col.operator("object.manifold_make_facet", icon="FACESEL")
            surgery_entries(layout)
            return
        col.operator("object.manifold_bridge", icon="MOD_SIMPLEDEFORM")
        col.operator("object.manifold_count_coinciding", icon="AUTOMERGE_ON")
        if features.kind_of(context.active_object) is None:
            layout.label(text="Select features to bridge their ports", icon="INFO")
        layout.label(text="Edit the connector to anchor or add facets", icon="INFO")


class VIEW3D_PT_manifold_moves(SculpturePanel, bpy.types.Panel):
    """The paper's two-sided → single-sided moves and the topology explorer
    (``operators/moves.py``); each says what it does before it does it."""
    bl_label = "Single-Sided Moves"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        col = self.layout.column(align=True)
        col.operator("object.manifold_make_single_sided", icon="MOD_CAST")
        col.operator("object.manifold_flip_end", icon="ARROW_LEFTRIGHT")
        col.operator("object.manifold_swap_rim", icon="FORCE_MAGNETIC")
        col.operator("object.manifold_insert_dyck_disk", icon="MESH_CIRCLE")
        col.operator("object.manifold_explore", icon="VIEWZOOM")


def build_state(collection):
    """(line, icon) saying how the last build's figures relate to the sculpture
    now, or None when they are of it."""
    s = sculpture.settings(collection)
    if s.last_error:
        return "From an earlier build: the last one failed", "ERROR"
    if sculpture.result_of(collection) is None:
        return "The result object was deleted: build to make it again", "ERROR"
    missing = sculpture.missing_connector(collection)
    if missing:
        return f"{missing} was deleted: build to make it again", "ERROR"
    if live.changed_since_build(collection):
        return "Changed since this build: build to check it", "QUESTION"
    report = sculpture.report_of(collection)
    if report is not None and report.draft:
        return (f"A live draft at level {report.levels} of {s.levels}: build for the full "
                f"levels", "INFO")
    return None


class VIEW3D_PT_manifold_topology(SculpturePanel, bpy.types.Panel):
    bl_label = "Topology"

    def draw(self, context):
        layout = self.layout
        coll = active_sculpture(context)
        report = sculpture.report_of(coll)
        if report is None:
            layout.label(text="Not built yet", icon="INFO")
            return
        state = build_state(coll)
        if state is not None:
            layout.label(text=state[0], icon=state[1])
        layout.label(text="Control Mesh", icon="MESH_DATA")
        _rows(layout, topology_rows(report))
        solid = solid_rows(report)
        if solid:
            layout.label(text="Solid", icon="MOD_SOLIDIFY")
            _rows(layout, solid)
        s = sculpture.settings(coll)
        layout.label(text="Display", icon="COLOR")
        grid = layout.grid_flow(columns=2, even_columns=True, align=True)
        for mode, label, _ in names.DISPLAY_MODES:
            grid.operator("object.manifold_display", text=label,
                          depress=s.display == mode).mode = mode
        rims = rim_rows(report, context.scene)
        if rims:
            layout.label(text="Rims", icon="MOD_CURVE")
            col = layout.column(align=True)
            for k, length, icon in rims:
                row = col.row(align=True)
                row.label(text=f"Rim {k}", icon=icon)
                row.label(text=length)
                row.operator("object.manifold_select_rim", text="Select",
                             icon="RESTRICT_SELECT_OFF").index = k
        if report.sides == 1:
            edit = context.edit_object
            if edit is not None and sculpture.is_connector(edit):
                layout.operator("object.manifold_move_seam", icon="MOD_EDGESPLIT")
            else:
                _message(layout, "Single-sided: edit the connector and select faces to move "
                                 "the seam there", "INFO")


class VIEW3D_PT_manifold_checks(SculpturePanel, bpy.types.Panel):
    bl_label = "Print Checks"

    def draw(self, context):
        layout = self.layout
        coll = active_sculpture(context)
        s = sculpture.settings(coll)
        report = sculpture.report_of(coll)
        if s.last_error:
            box = layout.box()
            box.alert = True
            _message(box, f"The last build failed: {s.last_error}", "ERROR")
        if report is None:
            layout.label(text="Not built yet: nothing checked", icon="INFO")
        else:
            state = build_state(coll)
            if state is not None:
                layout.label(text=state[0], icon=state[1])
            _rows(layout, check_rows(report, s.mm_per_unit, current=state is None,
                                     asking=live.checking(coll)))
            solid = report.solid
            for problem in [p for p in (*solid.problems, solid.disagreement) if p] if solid else []:
                box = layout.box()
                box.alert = True
                _message(box, problem, "ERROR")
        layout.operator("object.manifold_select_problem", icon="RESTRICT_SELECT_OFF")
        _draw_print(layout, coll, s, report)


def _draw_print(layout, coll, s, report):
    """Pose, scale, printer, and the print checks' figures and findings."""
    p = s.printing
    col = layout.column()
    col.use_property_split = True
    col.use_property_decorate = False
    col.prop(p, "pose")
    col.prop(p, "scale")
    if p.scale == "FIT":
        col.prop(p, "fit_mm")
    else:
        col.prop(s, "mm_per_unit")
    col.operator("object.manifold_override_printer", text="Override printer",
                 icon="CHECKBOX_HLT" if p.override_printer else "CHECKBOX_DEHLT",
                 depress=p.override_printer).on = not p.override_printer
    if p.override_printer:
        print_settings.draw_printer(col, p)
    printed = print_checks.report_of(coll)
    current = printed is not None and not print_checks.stale(coll)
    if not current and report is not None and report.solid is not None:
        _rows(layout, [("Print size", modelled_size(report, s.mm_per_unit, print_settings.fit(p)),
                        "NONE")])
    row = layout.row()
    row.scale_y = 1.2
    row.operator("object.manifold_print_checks", icon="CHECKMARK")
    if printed is None:
        return
    if not current:
        layout.label(text="Changed since these print checks: run them again",
                     icon="QUESTION")
    _rows(layout, print_rows(printed))
    for i, finding in enumerate(printed.findings):
        box = layout.box()
        _message(box, f"{finding.check.title()}: {finding.message}",
                 SEVERITY_ICONS[finding.severity])
        if len(finding.indices) and current:
            box.operator("object.manifold_select_finding", text="Select",
                         icon="RESTRICT_SELECT_OFF").index = i


class VIEW3D_PT_manifold_export(SculpturePanel, bpy.types.Panel):
    bl_label = "Export"

    def draw(self, context):
        layout = self.layout
        coll = active_sculpture(context)
        s = sculpture.settings(coll)
        report = sculpture.report_of(coll)
        if s.result is None or report is None:
            layout.label(text="Build the sculpture to export it", icon="INFO")
        elif build_state(coll) is not None:
            layout.label(text="Out of date: build before exporting", icon="ERROR")
        elif report.solid is not None and report.solid.pending:
            layout.label(text="Print checks running: export waits for them", icon="TIME")
        elif not report.printable:
            layout.label(text="Print checks failed: export refuses it", icon="ERROR")
        elif live.checking(coll):
            layout.label(text="manifold3d is checking: export waits for it", icon="TIME")
        elif held := build.referee_refusal(coll):
            _message(layout, f"Export refuses it: {held}", "ERROR")
        row = layout.row(align=True)
        for op in EXPORT_OPERATORS:
            row.operator(op.bl_idname, text=op.filename_ext[1:].upper(), icon="EXPORT")
        _message(layout, f"In millimetres: {units.scale_line(context.scene, s.mm_per_unit)}",
                 "NONE")


classes = (VIEW3D_PT_manifold_features, VIEW3D_PT_manifold_sculpture,
           VIEW3D_PT_manifold_connect, VIEW3D_PT_manifold_moves, VIEW3D_PT_manifold_topology,
           VIEW3D_PT_manifold_checks, VIEW3D_PT_manifold_export)
