"""The frame model: the paper's element and its assembly into constant arrays."""
from ._element import element_bending_stiffness, element_gravity_load, element_mass_matrix, shape_functions
from ._frame import Model, axial_tangent, build_model

__all__ = [
    "Model", "build_model", "axial_tangent", "element_mass_matrix", "element_bending_stiffness",
    "element_gravity_load", "shape_functions",
]
