"""Validated, SI-unit description of a geared rotor train (what a scenario file becomes).

The TOML loader (:mod:`bevelrotor.scenario`) turns a user's file into these dataclasses and
checks every value; :mod:`bevelrotor.system` turns them into matrices. Nothing here computes
physics.

Node labels are unique over the whole train (the paper numbers them 1..8 across both rotors).
Each rotor has its own local frame: z along the rotor axis, y vertical by default (gravity along
-y), x horizontal; per node 6 DOF in the order x, y, z, phi (about x), psi (about y), theta
(about z). A rotor's ``axis`` and ``y_axis`` place that frame in the global frame (Y up, gravity
along -Y); see :mod:`bevelrotor.model.kinematics`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

DIRECTIONS = ("x", "y", "z", "phi", "psi", "theta")


@dataclass
class Material:
    """Isotropic shaft material.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    G : float
        Shear modulus [Pa].
    density : float
        Mass density [kg/m^3].
    """

    name: str
    E: float
    G: float
    density: float

    @property
    def poisson(self) -> float:
        """Poisson ratio nu = E/(2G) - 1 [-] (used only for the Timoshenko shear factor)."""
        return self.E / (2.0 * self.G) - 1.0


@dataclass
class Segment:
    """A uniform shaft segment between two consecutive nodes of a rotor.

    Parameters
    ----------
    start, stop : node labels
        The segment spans from node ``start`` to node ``stop`` (consecutive on the rotor).
    outer_diameter, inner_diameter : float
        [m]; inner 0 for a solid shaft.
    material : str
        Key into the train's materials.
    elements : int
        Number of finite elements the segment is divided into (>= 1); the internal nodes are
        not user-addressable.
    shear : bool
        Timoshenko shear deformation on (True) or Euler-Bernoulli (False).
    """

    start: object
    stop: object
    outer_diameter: float
    inner_diameter: float = 0.0
    material: str = "steel"
    elements: int = 1
    shear: bool = True


@dataclass
class Disk:
    """Rigid disk or gear body at a node.

    Parameters
    ----------
    node : label
    mass : float  [kg]
    Jd : float  diametral moment of inertia [kg m^2]
    Jp : float  polar moment of inertia [kg m^2]
    """

    node: object
    mass: float
    Jd: float
    Jp: float
    name: str = ""


@dataclass
class Rotor:
    """One shaft line: ordered nodes at axial positions, segments, disks.

    Parameters
    ----------
    name : str
    nodes : list of labels
        In axial order.
    positions : list of float
        Axial coordinate z of each node in the rotor's frame [m], strictly increasing.
    segments : list of Segment
    disks : list of Disk
    axis : tuple of 3 floats or None
        Global direction (X, Y, Z; Y up) of the rotor's +z, horizontal; None: from the mesh
        graph (rotor 1 along +Z, parallel-axis mates in the same frame).
    y_axis : tuple of 3 floats or None
        Global direction of the rotor's +y, perpendicular to ``axis``; None: vertical up.
    """

    name: str
    nodes: list
    positions: list
    segments: list = field(default_factory=list)
    disks: list = field(default_factory=list)
    axis: tuple | None = None
    y_axis: tuple | None = None


@dataclass
class Mesh:
    """A gear mesh between gear 1 (on the driving side) and gear 2 (driven; its theta is eliminated).

    Parameters
    ----------
    gear1, gear2 : node labels
        Nodes carrying the two gears; on different rotors.
    pressure_angle : float
        alpha [rad]: the paper's alpha for bevel pairs; for parallel-axis pairs the transverse
        or the normal pressure angle, as ``pressure_plane`` says.
    spiral_angle : float
        Mid-spiral angle beta [rad] (bevel), or the helix angle at the pitch cylinder
        (parallel axes), >= 0.
    hand : str
        Hand of gear 1: "left" gives beta_1 = +beta, beta_2 = -beta (the paper's convention);
        "right" the reverse.
    cone_angle1, cone_angle2 : float
        Pitch cone angles delta_1, delta_2 [rad]; 0 for parallel-axis (spur/helical) gears.
    base_radius1, base_radius2 : float  r_b1, r_b2 [m]
    stiffness : float or None
        None: rigid mesh, applied as the exact constraint (eliminates gear 2's theta).
        A number [N/m]: penalty spring k_m along the line-of-action vector instead.
    damping : float
        Mesh damping along the line of action [N s/m] (penalty form only).
    kind : str or None
        "bevel", "external" (parallel axes, counter-rotating) or "internal" (parallel axes,
        ring gear 2, co-rotating); None: inferred (cone angles > 0: bevel, else external).
    teeth1, teeth2 : int or None
        Tooth counts; when given they define the speed ratio (the base radii the geometry).
    pressure_plane : str
        "transverse" or "normal": which pressure angle ``pressure_angle`` is (parallel kinds).
    """

    gear1: object
    gear2: object
    pressure_angle: float
    spiral_angle: float = 0.0
    hand: str = "left"
    cone_angle1: float = 0.0
    cone_angle2: float = 0.0
    base_radius1: float = 0.1
    base_radius2: float = 0.1
    stiffness: float | None = None
    damping: float = 0.0
    name: str = ""
    coefficients: dict | None = None  # explicit a1..d2, or "vector": 12 entries (model checks only)
    kind: str | None = None
    teeth1: int | None = None
    teeth2: int | None = None
    pressure_plane: str = "transverse"
    gear_geometry: dict | None = None  # tooth geometry (scenario/mesh_teeth.py): ISO mesh stiffness
    periodic: dict | None = None  # periodic mesh k(tau), e(tau) (analysis/mesh_periodic.py)


@dataclass
class Support:
    """Connection of a node to ground.

    Kinds and their parameters (all SI):

    ``rigid``
        ``directions``: subset of x, y, z, phi, psi, theta; those DOFs are eliminated exactly.
    ``linear``
        ``k`` and ``c``: 2x2 [[xx, xy], [yx, yy]] in N/m and N s/m; optionally ``table``: a list
        of (speed [rad/s of this rotor], k 2x2, c 2x2) rows, interpolated linearly in speed.
    ``spring``
        ``direction`` (one of the six) and ``k`` [N/m or N m/rad], optional ``c``.
    ``journal``
        360-degree plain cylindrical journal bearing, short-bearing theory: ``diameter``,
        ``length``, ``clearance_ratio`` (c/R: radial clearance c = clearance_ratio * R, whichever
        scenario key gave it, named in ``clearance_key``), ``viscosity`` [Pa s], optional
        ``load`` [N] (default: the statics, gravity plus the tooth forces of ``Train.torque``).
    ``tilting_pad``
        As journal, plus ``pads``, ``pad_arc`` [rad], ``pivot_offset`` [-], ``preload`` [-],
        ``load_on_pad`` (bool), ``condensation`` ("synchronous" or "whirl").
    """

    node: object
    kind: str
    params: dict = field(default_factory=dict)
    name: str = ""


@dataclass
class Train:
    """A whole geared rotor train.

    Parameters
    ----------
    rotors : list of Rotor
        The first rotor is the reference ("rotor 1"): all speeds are its speed.
    meshes : list of Mesh
    supports : list of Support
    materials : dict of str -> Material
    gravity : float
        [m/s^2], along the global -Y (the -y of every rotor in its default frame), used for the
        static bearing loads.
    torque : float
        Steady torque [N m] on rotor 1 about its own +z (``[operating] torque``): its static tooth
        forces add to the bearing loads (:mod:`bevelrotor.system.statics`); 0 = the paper's loads.
        None: not known yet (``[operating] power`` without a speed to convert it at).
    power : float or None
        ``[operating] power`` [W] when the torque was given as a power: torque = power / Omega_1
        at the scenario's ``[analysis] speed_rpm`` (or at the export speed, which replaces it).
    """

    name: str
    rotors: list
    meshes: list = field(default_factory=list)
    supports: list = field(default_factory=list)
    materials: dict = field(default_factory=dict)
    gravity: float = 9.81
    torque: float | None = 0.0
    power: float | None = None
    #: where the train was read from (error messages): the scenario file and the file or ``--set``
    #: each key path came from (see :mod:`bevelrotor.scenario`); empty for a train built in code
    source: str = field(default="", repr=False, compare=False)
    origins: dict = field(default_factory=dict, repr=False, compare=False)
