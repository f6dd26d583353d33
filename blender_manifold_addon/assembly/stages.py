"""Stages of the modelling as subsets of a sculpture's control mesh (no bpy).

The paper tells its method with them: the features alone (Figs. 8b, 11a), the features and
the first connecting quads (8c, 17a), the features and the one piece of
connecting mesh that the symmetry copies, before its copies are made (11b).
A skeleton picture of a stage draws only its faces (``--stage`` of the
batch's ``--skeleton-png``)."""

import numpy as np

from ..core.mesh import PolyMesh
from .combine import Assembly


class StageError(ValueError):
    """A stage the sculpture cannot show (no features, no symmetry, ...)."""


def feature_faces(assembly: Assembly) -> np.ndarray:
    """Per control face: whether a feature (not the connector) made it. The
    connector, when there is one, is the last part (``combine``)."""
    features = len(assembly.parts) - (assembly.connector_positions is not None)
    return assembly.face_origin[:, 0] < features


def stage_faces(assembly: Assembly, stage: str) -> np.ndarray:
    """Per control face: whether stage ``stage`` (a key of
    ``model.settings.SKELETON_STAGES``) shows it. Raises ``StageError``
    saying why the sculpture has no such stage."""
    mesh = assembly.mesh
    feature = feature_faces(assembly)
    if stage == "piece":
        first = assembly.face_origin[:, 2] == 0
        if first.all():
            raise StageError("it has no symmetry copies (no symmetry mode, or --jitter or "
                             "--grade made them independent), so its one piece is the whole")
        if feature.all():
            raise StageError("it has no connecting mesh, whose piece the copies repeat")
        return feature | first
    if not feature.any():
        raise StageError("it has no features: its control mesh is all connecting mesh")
    if stage == "features":
        return feature
    if stage == "quads":
        if feature.all():
            raise StageError("it has no connecting mesh: its control mesh is all features")
        on_feature = np.zeros(mesh.n_vertices, dtype=bool)
        on_feature[mesh.corner_verts[feature[mesh.corner_faces]]] = True
        touching = np.zeros(mesh.n_faces, dtype=bool)
        np.logical_or.at(touching, mesh.corner_faces, on_feature[mesh.corner_verts])
        return feature | touching
    raise StageError(f"no stage {stage!r}")


def only_faces(mesh: PolyMesh, keep: np.ndarray) -> PolyMesh:
    """The faces of ``mesh`` where ``keep`` holds, with the vertices they use."""
    keep = np.asarray(keep, dtype=bool)
    corners = np.repeat(keep, mesh.face_sizes)
    sizes = mesh.face_sizes[keep]
    return PolyMesh(mesh.vertices, mesh.corner_verts[corners],
                    np.concatenate([[0], np.cumsum(sizes)])).without_unused()
