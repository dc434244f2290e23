"""The beam element of the paper (Takahashi, Shimizu, Suzuki, eq. 3-18).

Element coordinates ``e = [x_A, y_A, x'_A, y'_A, x_B, y_B, x'_B, y'_B]``: the positions (m) and the
slopes ``dr/dx`` (dimensionless) at both ends. Mass and bending stiffness are constant; the axial
force follows the chord strain ``(l_d - l) / l`` and is the only nonlinear term.
"""
import numpy as np

__all__ = ["element_mass_matrix", "element_bending_stiffness", "element_gravity_load", "shape_functions"]


def shape_functions(xi, length):
    """Cubic Hermite shape functions of paper eq. 3 (the scalar ones: 4 values, for x and y alike).

    Parameters
    ----------
    xi : float or ndarray
        Position along the element divided by its length, 0..1.
    length : float
        Undeformed element length l, m.

    Returns
    -------
    ndarray, shape (4, ...)
        Weights of x_A (or y_A), the slope at A, x_B, the slope at B.
    """
    xi = np.asarray(xi, dtype=float)
    return np.array([
        1 - 3 * xi**2 + 2 * xi**3,
        length * (xi - 2 * xi**2 + xi**3),
        3 * xi**2 - 2 * xi**3,
        length * (xi**3 - xi**2),
    ])


def _spread(scalar):
    """Place a 4x4 scalar matrix into the 8x8 one acting on x and y alike (eq. 6 and 15)."""
    out = np.zeros((8, 8))
    out[0::2, 0::2] = scalar
    out[1::2, 1::2] = scalar
    return out


def element_mass_matrix(density, area, length):
    """Consistent mass matrix of paper eq. 6, kg (kg m, kg m^2 on the slope entries).

    Parameters
    ----------
    density : float
        rho, kg/m^3.
    area : float
        A, m^2.
    length : float
        l, m.
    """
    l = length
    scalar = np.array([
        [13 / 35, 11 * l / 210, 9 / 70, -13 * l / 420],
        [11 * l / 210, l**2 / 105, 13 * l / 420, -(l**2) / 140],
        [9 / 70, 13 * l / 420, 13 / 35, -11 * l / 210],
        [-13 * l / 420, -(l**2) / 140, -11 * l / 210, l**2 / 105],
    ])
    return density * area * l * _spread(scalar)


def element_bending_stiffness(young, inertia, length):
    """Constant bending stiffness ``EI ∫ S''ᵀ S'' dx`` of paper eq. 15, N/m (N, N m on slope entries).

    Parameters
    ----------
    young : float
        E, Pa.
    inertia : float
        I, m^4.
    length : float
        l, m.
    """
    l = length
    scalar = np.array([
        [12, 6 * l, -12, 6 * l],
        [6 * l, 4 * l**2, -6 * l, 2 * l**2],
        [-12, -6 * l, 12, -6 * l],
        [6 * l, 2 * l**2, -6 * l, 4 * l**2],
    ])
    return young * inertia / l**3 * _spread(scalar)


def element_gravity_load(density, area, length, gravity):
    """Consistent load ``∫ Sᵀ (0, -ρAg) dx`` of gravity g along -y, N (N m on slope entries).

    The shape functions act on global positions and slopes, so the load is constant, whatever the
    element's orientation or motion.

    Parameters
    ----------
    density, area, length : float
        rho (kg/m^3), A (m^2), l (m).
    gravity : float
        g, m/s^2.
    """
    w = density * area * gravity
    l = length
    return w * np.array([0.0, -l / 2, 0.0, -(l**2) / 12, 0.0, -l / 2, 0.0, l**2 / 12])
