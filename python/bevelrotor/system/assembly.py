"""Assembly of a geared rotor train: M, C, G(Omega), K and the constraint transform T.

Full coordinates q (6 DOF per finite-element node, every rotor in its own frame) are related to
the reduced, independent coordinates q_r by q = T q_r. T eliminates exactly

* every rigidly supported DOF (q_i = 0; no large-number penalty), and
* for every rigid gear mesh, the driven gear's theta through the constraint (5)
  (the paper's choice: 8 x 6 - 1 = 47 DOF for its system before supports).

so that M_r = T^T M T, K_r = T^T K T, C_r = T^T C T, G_r = T^T G T and Q_r = T^T Q. Every
result is mapped back with T and reported in physical, full coordinates.

Speeds: the first rotor is the reference. Omega is its speed [rad/s]; every other rotor runs at
ratio_i * Omega (magnitudes: teeth1/teeth2 or r_b1/r_b2 per mesh) in the sense spin_i = +-1
about its own +z, both from the mesh kinematics (:mod:`bevelrotor.model.kinematics`: external
parallel pairs counter-rotate, internal ones co-rotate, bevel pairs as in the paper).
G(Omega) = sum_i spin_i ratio_i Omega G_i, G_i per unit speed about +z.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import sparse

from bevelrotor import BevelRotorError
from bevelrotor.elements.disk import RigidDisk
from bevelrotor.elements.shaft import ShaftElement
from bevelrotor.elements.supports import make_support
from bevelrotor.model import kinematics
from bevelrotor.model.mesh import MeshGeometry
from bevelrotor.model.spec import DIRECTIONS, Train
from bevelrotor.system.reduced import DENSE_MAX, Reduced
from bevelrotor.system.stamps import Stamps as _Stamps

NDOF = 6
_DIR_INDEX = {d: i for i, d in enumerate(DIRECTIONS)}


@dataclass(frozen=True)
class Node:
    """A finite-element node: its label (user nodes keep theirs), rotor, axial position [m]."""

    label: object
    rotor: int
    z: float
    user: bool


class RotorTrain:
    """The finite-element model of a :class:`bevelrotor.model.spec.Train`.

    Parameters
    ----------
    train : Train
        Validated description (see :mod:`bevelrotor.scenario`).
    """

    def __init__(self, train: Train):
        if train.torque is None:  # [operating] power with no speed to turn it into a torque
            raise BevelRotorError(
                f"{train.source + ': ' if train.source else ''}operating.power {train.power:g} W: the torque it "
                "transmits is P / Omega_1, which needs a speed: give [analysis] speed_rpm (or export --speed), "
                "or give operating.torque instead"
            )
        self.train = train
        self.nodes: list[Node] = []
        self._node_index: dict = {}
        self._elements: list[tuple[int, int, ShaftElement]] = []
        self._build_nodes()
        self.n = NDOF * len(self.nodes)
        try:
            self.frames, explicit = kinematics.rotor_frames(train, self.rotor_of)
            problems = list(kinematics.frame_problems(train, self.rotor_of, self.frames, explicit))
            self.kinematics = None if problems else kinematics.resolve(train, self.rotor_of, self.frames)
        except BevelRotorError as e:  # rotor axes and mesh kinds: the messages name the key
            raise BevelRotorError(f"{train.source}: {e}" if train.source else str(e)) from None
        for i, key, reason in problems:
            raise BevelRotorError(f"{self.locate(('meshes', i, key))}: {reason}")
        self.meshes = []
        for i, (m, k) in enumerate(zip(train.meshes, self.kinematics)):
            try:
                self.meshes.append((m, self._geometry(m, k)))
            except (ValueError, ArithmeticError) as e:  # BevelRotorError is a ValueError
                raise BevelRotorError(f"{self.locate(('meshes', i))}: {e}") from None
        try:
            self.ratios, self.spin = kinematics.spin_and_ratios(train, self.rotor_of, self.kinematics)
        except BevelRotorError as e:  # a kinematically locked gear train
            raise BevelRotorError(f"{self.locate(('meshes',))}: {e}") from None
        self.supports = [make_support(s, self, i) for i, s in enumerate(train.supports)]
        self._assemble_constant()
        if self.n_reduced == 0:
            raise BevelRotorError(
                f"{self.locate(('supports',))}: every DOF is fixed rigidly (by the supports and the "
                "mesh constraints): the train cannot move, there is nothing to analyse"
            )

    def locate(self, path) -> str:
        """``"<file>: <key path>"`` of a scenario key (the file it came from), for error messages.

        Parameters
        ----------
        path : tuple
            Key path, e.g. ``("supports", 2)``.
        """
        from bevelrotor.scenario.schema import _Ctx, _fmt_path

        where = _Ctx(self.train.source or "", self.train.origins).where(path)
        key = _fmt_path(path)
        return f"{where}: {key}" if where else key

    # ------------------------------------------------------------------ topology
    def _build_nodes(self):
        for r, rotor in enumerate(self.train.rotors):
            z_of = dict(zip(rotor.nodes, rotor.positions))
            seg_by_start = {}
            for seg in rotor.segments:
                seg_by_start[seg.start] = seg
            for k, label in enumerate(rotor.nodes):
                self._add_node(Node(label, r, float(z_of[label]), True))
                if k + 1 == len(rotor.nodes):
                    break
                nxt = rotor.nodes[k + 1]
                seg = seg_by_start.get(label)
                if seg is None or seg.stop != nxt:
                    raise BevelRotorError(f"rotors[{r}]: no segment from node {label} to node {nxt}")
                mat = self.train.materials[seg.material]
                length = (z_of[nxt] - z_of[label]) / seg.elements
                for e in range(seg.elements):
                    a = len(self.nodes) - 1
                    if e + 1 < seg.elements:
                        self._add_node(Node(f"{label}-{nxt}#{e + 1}", r, z_of[label] + (e + 1) * length, False))
                        b = len(self.nodes) - 1
                    else:
                        b = None  # the next user node, added on the next loop pass
                    el = ShaftElement(
                        length, seg.outer_diameter, seg.inner_diameter, mat.E, mat.G, mat.density, seg.shear
                    )
                    self._elements.append((a, b, el))
        # Resolve the element end that points at the following user node.
        fixed = []
        for a, b, el in self._elements:
            fixed.append((a, a + 1 if b is None else b, el))
        self._elements = fixed

    def _add_node(self, node: Node):
        if node.label in self._node_index:
            raise BevelRotorError(f"node {node.label!r}: label used twice")
        self._node_index[node.label] = len(self.nodes)
        self.nodes.append(node)

    def node(self, label) -> Node:
        try:
            return self.nodes[self._node_index[label]]
        except KeyError:
            raise BevelRotorError(f"node {label!r}: no such node") from None

    def dof(self, label, direction: str) -> int:
        """Full-coordinate index of DOF ``direction`` (x, y, z, phi, psi, theta) at node ``label``."""
        if direction not in _DIR_INDEX:
            raise BevelRotorError(f"direction {direction!r}: must be one of {', '.join(DIRECTIONS)}")
        self.node(label)
        return NDOF * self._node_index[label] + _DIR_INDEX[direction]

    @cached_property
    def dof_names(self) -> list[tuple[str, object, str]]:
        """(rotor name, node label, direction) of every full DOF, in index order."""
        out = []
        for nd in self.nodes:
            for d in DIRECTIONS:
                out.append((self.train.rotors[nd.rotor].name, nd.label, d))
        return out

    def rotor_of(self, label) -> int:
        return self.node(label).rotor

    def _geometry(self, m, kin) -> MeshGeometry:
        """The mesh's geometry in its gears' own frames (parallel kinds: frame 2 seen from frame 1)."""
        explicit = None
        if m.coefficients is not None:
            explicit = (
                tuple(m.coefficients["vector"])
                if "vector" in m.coefficients
                else tuple(m.coefficients[k] for k in ("a1", "b1", "c1", "d1", "a2", "b2", "c2", "d2"))
            )
        frame12 = None
        if kin.kind != "bevel":
            R1, R2 = self.frames[self.rotor_of(m.gear1)], self.frames[self.rotor_of(m.gear2)]
            frame12 = tuple(map(tuple, R1.T @ R2))
        teeth = (m.teeth1, m.teeth2) if getattr(m, "teeth1", None) and getattr(m, "teeth2", None) else None
        return MeshGeometry(
            m.pressure_angle,
            m.spiral_angle,
            m.cone_angle1,
            m.cone_angle2,
            m.base_radius1,
            m.base_radius2,
            m.hand,
            explicit,
            kin.kind,
            getattr(m, "pressure_plane", "transverse"),
            frame12,
            teeth,
        )

    # ------------------------------------------------------------------ matrices
    def _assemble_constant(self):
        """Sparse (CSR) assembly of M, K0, C0, the per-unit-speed G_i and the shaft stiffness."""
        n = self.n
        M, K, C = _Stamps(n), _Stamps(n), _Stamps(n)
        Gr = [_Stamps(n) for _ in self.train.rotors]
        Ksh = _Stamps(n)
        for a, b, el in self._elements:
            idx = np.r_[NDOF * a : NDOF * a + NDOF, NDOF * b : NDOF * b + NDOF]
            ke = el.stiffness()
            K.add(idx, ke)
            Ksh.add(idx, ke)
            M.add(idx, el.mass())
            Gr[self.nodes[a].rotor].add(idx, el.gyroscopic())
        for rotor in self.train.rotors:
            for dk in rotor.disks:
                disk = RigidDisk(dk.mass, dk.Jd, dk.Jp)
                i = NDOF * self._node_index[dk.node]
                idx = np.arange(i, i + NDOF)
                M.add(idx, disk.mass_matrix())
                Gr[self.nodes[i // NDOF].rotor].add(idx, disk.gyroscopic())
        for m, geo in self.meshes:
            if m.stiffness is None:
                continue
            v, idx = self.mesh_vector(m, geo)
            K.add(idx, m.stiffness * np.outer(v, v))
            C.add(idx, m.damping * np.outer(v, v))
        for sup in self.supports:
            sup.add_constant(K, C)
        self.M_sparse, self.K0_sparse, self.C0_sparse = M.tocsr(), K.tocsr(), C.tocsr()
        self.G_unit_sparse = [g.tocsr() for g in Gr]
        self.K_shaft_sparse = Ksh.tocsr()

    # Dense views of the constant matrices, built on first use (the historical attributes).
    @cached_property
    def M(self) -> np.ndarray:
        return self.M_sparse.toarray()

    @cached_property
    def K0(self) -> np.ndarray:
        return self.K0_sparse.toarray()

    @cached_property
    def C0(self) -> np.ndarray:
        return self.C0_sparse.toarray()

    @cached_property
    def G_unit(self) -> list:
        return [g.toarray() for g in self.G_unit_sparse]

    @cached_property
    def K_shaft(self) -> np.ndarray:
        return self.K_shaft_sparse.toarray()

    def mesh_vector(self, m, geo: MeshGeometry):
        """Line-of-action vector and its full DOF indices (all six DOFs of gear 1, then of gear 2)."""
        idx = [self.dof(m.gear1, d) for d in DIRECTIONS] + [self.dof(m.gear2, d) for d in DIRECTIONS]
        return geo.vector(), idx

    #: Lowest rotor-1 speed [rad/s] at which a model with oil-film bearings is evaluated (1 rpm): a
    #: journal at rest carries no hydrodynamic film, and short-bearing theory has no limit at 0.
    OIL_FILM_MIN_SPEED = np.pi / 30.0

    @cached_property
    def min_speed(self) -> float:
        """Lowest rotor-1 speed [rad/s] the model is defined at: 0, or 1 rpm with oil-film bearings."""
        return self.OIL_FILM_MIN_SPEED if any(s.kind in ("journal", "tilting_pad") for s in self.supports) else 0.0

    def evaluated_speed(self, speed: float) -> float:
        """``speed`` [rad/s], raised to :attr:`min_speed` (oil-film bearings need a film)."""
        return max(float(speed), self.min_speed)

    def rotor_speeds(self, speed: float) -> np.ndarray:
        """Speed of every rotor [rad/s] for rotor-1 speed ``speed`` [rad/s] (magnitudes; the
        sense about each rotor's own +z is :attr:`spin`)."""
        return self.ratios * speed

    def gyroscopic(self, speed: float) -> np.ndarray:
        """Full gyroscopic matrix G(speed) [N m s], dense."""
        return self.gyroscopic_sparse(speed).toarray()

    def gyroscopic_sparse(self, speed: float) -> sparse.csr_matrix:
        """G(speed) as CSR: every rotor's unit-speed matrix times its signed speed (spin sense)."""
        G = sparse.csr_matrix((self.n, self.n))
        for Gi, w, sg in zip(self.G_unit_sparse, self.rotor_speeds(speed), self.spin):
            G = G + (sg * w) * Gi
        return G

    def speed_stamps(self, speed: float, whirl: float | None = None):
        """The speed-dependent support terms (Delta K, Delta C) as small CSR matrices [SI]."""
        Ks, Cs = _Stamps(self.n), _Stamps(self.n)
        for sup in self.supports:
            sup.add_speed_dependent(Ks, Cs, self.rotor_speeds(speed), whirl)
        return Ks.tocsr(), Cs.tocsr()

    def matrices_sparse(self, speed: float, whirl: float | None = None):
        """Full M, C, G, K at rotor-1 speed ``speed`` [rad/s] as CSR matrices [SI]."""
        dK, dC = self.speed_stamps(speed, whirl)
        return self.M_sparse, self.C0_sparse + dC, self.gyroscopic_sparse(speed), self.K0_sparse + dK

    def matrices(self, speed: float, whirl: float | None = None):
        """Full M, C, G, K [SI] at rotor-1 speed ``speed`` [rad/s], dense (see :meth:`matrices_sparse`).

        Speed-dependent bearings are evaluated at the speed of the rotor they support; tilting-pad
        bearings are condensed at whirl frequency ``whirl`` (default: synchronous).
        """
        return tuple(a.toarray() for a in self.matrices_sparse(speed, whirl))

    # ------------------------------------------------------------------ constraints
    @cached_property
    def fixed_dofs(self) -> list[int]:
        out = set()
        for sup in self.supports:
            out.update(sup.fixed_dofs())
        return sorted(out)

    @cached_property
    def T_sparse(self) -> sparse.csr_matrix:
        """Constraint transform q = T q_r (n x n_r), CSR: a selection plus one row per rigid mesh."""
        fixed = set(self.fixed_dofs)
        rows, dep = [], []
        for mi, (m, geo) in enumerate(self.meshes):
            if m.stiffness is not None:
                continue
            v, idx = self.mesh_vector(m, geo)
            rows.append((np.asarray(v, float), np.asarray(idx)))
            dep_dof = self.dof(m.gear2, "theta")
            if dep_dof in fixed:
                raise BevelRotorError(
                    f"{self.locate(('meshes', mi, 'gear2'))}: node {m.gear2!r} theta is rigidly supported, but a "
                    "rigid mesh eliminates it"
                )
            if dep_dof in dep:
                raise BevelRotorError(
                    f"{self.locate(('meshes', mi, 'gear2'))}: node {m.gear2!r} is the driven gear of two rigid meshes"
                )
            dep.append(dep_dof)
        skip = fixed | set(dep)
        indep = [i for i in range(self.n) if i not in skip]
        col_of = np.full(self.n, -1)
        col_of[indep] = np.arange(len(indep))
        r = list(indep)
        c = list(range(len(indep)))
        v = [1.0] * len(indep)
        if rows:
            # Constraint rows Cc q = 0 touch only the mesh DOFs: solve for the dependent ones.
            touched = sorted({int(i) for _, idx in rows for i in idx} | set(dep))
            pos = {d: k for k, d in enumerate(touched)}
            Cc = np.zeros((len(rows), len(touched)))
            for k, (vv, idx) in enumerate(rows):
                for a, i in zip(vv, idx):
                    Cc[k, pos[int(i)]] += a
            Cd = Cc[:, [pos[d] for d in dep]]
            if np.linalg.cond(Cd) > 1e12:
                raise BevelRotorError(f"{self.locate(('meshes',))}: the rigid mesh constraints are not independent")
            ind_t = [d for d in touched if col_of[d] >= 0]
            R = -np.linalg.solve(Cd, Cc[:, [pos[d] for d in ind_t]])
            for k, d in enumerate(dep):
                for j, i in enumerate(ind_t):
                    if R[k, j] != 0.0:
                        r.append(d)
                        c.append(int(col_of[i]))
                        v.append(R[k, j])
        self.independent_dofs = indep
        self.dependent_dofs = dep
        return sparse.csr_matrix((v, (r, c)), shape=(self.n, len(indep)))

    @cached_property
    def T(self) -> np.ndarray:
        """Constraint transform, q = T q_r (n x n_r), dense (see :attr:`T_sparse`)."""
        return self.T_sparse.toarray()

    @property
    def n_reduced(self) -> int:
        return self.T_sparse.shape[1]

    @property
    def is_sparse(self) -> bool:
        """True when analyses run sparse (more than :data:`DENSE_MAX` reduced DOF)."""
        return self.n_reduced > DENSE_MAX

    def reduce(self, A) -> sparse.csr_matrix:
        """T^T A T for a full sparse (or dense) A, by indexing: T is a selection plus the rows R
        of the dependent (driven-gear) DOFs, so T^T A T = A_II + A_ID R + R^T A_DI + R^T A_DD R."""
        T = self.T_sparse
        A = sparse.csr_matrix(A)
        ind, dep = self.independent_dofs, self.dependent_dofs
        out = A[ind][:, ind]
        if dep:
            R = T[dep]
            Ad = A[dep]
            out = out + A[ind][:, dep] @ R + R.T @ Ad[:, ind] + R.T @ Ad[:, dep] @ R
        return sparse.csr_matrix(out)

    @cached_property
    def _reduced_constant_sparse(self) -> dict:
        """Speed-independent reduced matrices, CSR: M, K (K0), C (C0), G (per rotor, unit speed)."""
        return {
            "M": self.reduce(self.M_sparse),
            "K": self.reduce(self.K0_sparse),
            "C": self.reduce(self.C0_sparse),
            "G": [self.reduce(g) for g in self.G_unit_sparse],
        }

    @cached_property
    def _reduced_constant(self) -> dict:
        """The same, dense for small models (see :data:`DENSE_MAX`)."""
        parts = self._reduced_constant_sparse
        if not self.is_sparse:
            parts = {k: ([g.toarray() for g in v] if k == "G" else v.toarray()) for k, v in parts.items()}
        return parts

    def reduced_stamps(self, speed: float, whirl: float | None = None):
        """Reduced speed-dependent support terms (T^T dK T, T^T dC T), CSR."""
        dK, dC = self.speed_stamps(speed, whirl)
        z = sparse.csr_matrix((self.n_reduced, self.n_reduced))
        return (self.reduce(dK) if dK.nnz else z), (self.reduce(dC) if dC.nnz else z)

    def reduced(self, speed: float, whirl: float | None = None) -> Reduced:
        """Reduced system at rotor-1 speed ``speed`` [rad/s]: T^T {M, C, G, K} T (see :class:`Reduced`).

        The constant parts are reduced once per model; per speed only the bearing stamps (a few
        DOFs) are reduced and added. Dense arrays for models up to :data:`DENSE_MAX` reduced DOF,
        CSR above.
        """
        rc = self._reduced_constant
        w = self.rotor_speeds(speed)
        if not self.is_sparse:
            stamps = (_Stamps(self.n), _Stamps(self.n))
            for sup in self.supports:
                sup.add_speed_dependent(stamps[0], stamps[1], w, whirl)
        else:
            dK, dC = self.reduced_stamps(speed, whirl)
        ws = w * np.asarray(self.spin, dtype=float)  # signed speeds: each rotor's sense about its +z
        if self.is_sparse:
            G = rc["G"][0] * ws[0]
            for Gi, wi in zip(rc["G"][1:], ws[1:]):
                G = G + wi * Gi
            K = rc["K"] + dK if dK.nnz else rc["K"]
            C = rc["C"] + dC if dC.nnz else rc["C"]
            return Reduced(rc["M"], C, G, K, self.T_sparse, speed)
        G = sum(wi * Gi for Gi, wi in zip(rc["G"], ws))
        K, C = rc["K"].copy(), rc["C"].copy()
        T = self.T
        for A, st in zip((K, C), stamps):
            r, c, v = st.triplets()
            if len(v):
                # T^T dA T for a few entries: sum_k v_k T[r_k]^T T[c_k], dense and small.
                A += (T[r] * v[:, None]).T @ T[c]
        return Reduced(rc["M"].copy(), C, G, K, T, speed)

    # ------------------------------------------------------------------ statics
    def gravity_direction(self, rotor: int) -> np.ndarray:
        """Unit lateral direction (x, y) of gravity in rotor ``rotor``'s frame (default (0, -1))."""
        g = self.frames[rotor].T @ -kinematics.UP
        return g[:2] / np.linalg.norm(g[:2])

    @cached_property
    def gravity_reactions(self) -> dict:
        """Static reaction (R_x, R_y) [N] of each lateral support on the shaft, from gravity statics.

        Each rotor is solved on its own, in its x-z and y-z planes with the components of the
        global gravity in its own frame (shaft and disk weights, consistent nodal loads), pinned
        laterally at its lateral support nodes. Gear forces are not included (the paper gives no
        transmitted torque). Gravity is global: turning a rotor's frame turns these vectors with it.
        """
        from bevelrotor.system.statics import plane_reactions

        g = self.train.gravity
        out = {}
        for r, rotor in enumerate(self.train.rotors):
            sup_nodes = sorted(
                {s.node for s in self.supports if s.lateral and self.rotor_of(s.node) == r},
                key=lambda lab: self._node_index[lab],
            )
            if not sup_nodes:
                continue
            if len(sup_nodes) < 2:
                i = next((i for i, s in enumerate(self.supports) if s.node == sup_nodes[0]), None)
                raise BevelRotorError(
                    f"{self.locate(('supports', i) if i is not None else ('rotors', r))}: rotor {rotor.name!r} has "
                    "one lateral support only: gravity statics needs two; give the bearing's 'load'"
                )
            gdir = self.gravity_direction(r)
            react = {lab: np.zeros(2) for lab in sup_nodes}
            for k, (w, rot) in enumerate((("x", "psi"), ("y", "phi"))):
                if gdir[k] == 0.0:
                    continue
                dofs = [
                    NDOF * i + d
                    for i, nd in enumerate(self.nodes)
                    if nd.rotor == r
                    for d in (_DIR_INDEX[w], _DIR_INDEX[rot])
                ]
                Kp = self.K_shaft_sparse[dofs][:, dofs].toarray()
                Mp = self.M_sparse[dofs][:, dofs].toarray()
                ew = np.array([1.0 if i % 2 == 0 else 0.0 for i in range(len(dofs))])
                f = g * gdir[k] * Mp @ ew
                fixed = [dofs.index(self.dof(lab, w)) for lab in sup_nodes]
                reaction = plane_reactions(Kp, f, fixed)
                for lab, i in zip(sup_nodes, fixed):
                    react[lab][k] = float(reaction[i])
            out.update(react)
        return out

    @cached_property
    def static_reactions(self) -> dict:
        """Static reaction (R_x, R_y) [N] of each lateral support on the shaft: gravity plus the
        tooth forces of ``[operating] torque`` (:func:`bevelrotor.system.statics.static_reactions`);
        :attr:`gravity_reactions` itself when the torque is 0."""
        if not self.train.torque:
            return self.gravity_reactions
        from bevelrotor.system.statics import static_reactions

        return static_reactions(self)

    def gravity_loads(self) -> dict:
        """Static load [N] carried by each lateral support node, from gravity statics: the size
        of :attr:`gravity_reactions`, negative where the support holds the shaft down."""
        cached = self.__dict__.get("_gravity_loads")
        if cached is None:  # speed-independent, read by every bearing at every speed
            cached = {}
            for lab, R in self.gravity_reactions.items():
                up = -self.gravity_direction(self.rotor_of(lab))
                cached[lab] = float(np.copysign(np.hypot(*R), R @ up))
            self.__dict__["_gravity_loads"] = cached
        return dict(cached)

    # ------------------------------------------------------------------ output helpers
    def node_dofs(self, label) -> dict[str, int]:
        return {d: self.dof(label, d) for d in DIRECTIONS}

    def summary(self) -> dict:
        return {
            "nodes": len(self.nodes),
            "user_nodes": sum(nd.user for nd in self.nodes),
            "dof_full": self.n,
            "dof_after_mesh": self.n - sum(1 for m, _ in self.meshes if m.stiffness is None),
            "dof_reduced": self.n_reduced,
            "fixed_dofs": len(self.fixed_dofs),
            "speed_ratios": [float(r) for r in self.ratios],
            "spin_senses": [int(s) for s in self.spin],
        }
