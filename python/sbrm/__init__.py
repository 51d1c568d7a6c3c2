"""sbrm: surface-based reservoir models from Python.

The library's stages (not the command line): a model from a file or a dict, changed and read again;
its surfaces, PLC and exact check; a TetGen or CGAL Mesh_3 tet mesh with its quality per tet as
numpy arrays (views of the C++ data, no copies); the median-dual mesh; a waterflood with its time
series.

    import sbrm
    model = sbrm.load_model("data/paper/model.yaml")
    mesh = sbrm.mesh(model, "tetgen", target_edge_length=40)
    print(mesh.tets.shape, (mesh.aspect_ratio > 6).mean(), mesh.dihedral_deg.min())
    m = mesh.to_meshio()
"""
import json as _json

from ._sbrm import (  # noqa: F401
    DualMesh,
    Mesh,
    MeshingError,
    Model,
    ModelError,
    PlcCheckError,
    SbrmError,
    Simulation,
    Surfaces,
    __version__,
    cgal_mesh3,
    mesh,
    simulate,
    surfaces,
)
from ._sbrm import _read_model_file

__all__ = [
    "DualMesh", "Mesh", "MeshingError", "Model", "ModelError", "PlcCheckError", "SbrmError", "Simulation",
    "Surfaces", "cgal_mesh3", "load_model", "mesh", "model_from_dict", "simulate", "surfaces",
]


def load_model(path):
    """Reads and validates a model file (YAML or JSON, data/README.md).

    Raises ModelError with .problems (file, line, column, object, message per problem) and the first
    problem's .file, .line, .column and .object when the model is invalid.
    """
    return _read_model_file(str(path))


def model_from_dict(d, name="<dict>"):
    """A model from a Python dict of the model file's structure; errors name `name` and the line of
    the dict's JSON text (one key per line)."""
    return Model.from_text(_json.dumps(d, indent=1), name)
