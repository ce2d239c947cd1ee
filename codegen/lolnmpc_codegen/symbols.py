"""Named symbol vectors: the one place that owns every slice of a state,
input, parameter or measurement vector (no magic indices in the models)."""

from dataclasses import dataclass

import casadi as ca


UNIT_QUATERNION = "unit_quaternion"
"""Group kind: a unit quaternion, w first (golden points draw it on the unit sphere)."""

BODY_RATES = "body_rates"
"""Group kind: body rates (golden points set them large)."""

GROUP_KINDS = (None, UNIT_QUATERNION, BODY_RATES)


@dataclass(frozen=True)
class Group:
    """A named block of a vector: its component suffixes and their unit.

    ``kind`` says what the golden points must respect (a unit quaternion)
    or probe (body rates); ``typical`` is the (low, high) range of typical
    values that golden points draw from where nothing else fixes them (a
    measurement or reference group that is not a state, an unbounded input).
    """

    name: str
    components: tuple
    unit: str
    kind: str | None = None
    typical: tuple | None = None

    @property
    def size(self):
        return len(self.components)


class Layout:
    """An ordered set of groups, and a CasADi symbol laid out by them."""

    def __init__(self, symbol_name, groups):
        self.groups = tuple(groups)
        self.size = sum(group.size for group in self.groups)
        self.symbol = ca.SX.sym(symbol_name, self.size)
        self._starts = {}
        start = 0
        for group in self.groups:
            if group.name in self._starts:
                raise ValueError(f"layout {symbol_name}: group {group.name!r} declared twice")
            self._starts[group.name] = start
            start += group.size

    def start(self, name):
        """Index of the first component of group ``name``."""
        return self._starts[name]

    def group(self, name):
        """The declared group ``name``."""
        return next(group for group in self.groups if group.name == name)

    def of(self, vector, name):
        """The slice of ``vector`` (laid out like this layout) that group ``name`` owns."""
        start = self._starts[name]
        return vector[start : start + self.group(name).size]

    def __getitem__(self, name):
        """The slice of this layout's own symbol owned by group ``name``."""
        return self.of(self.symbol, name)

    def names(self):
        """Component names, ``<group>_<component>`` (or the group name for scalars)."""
        return [
            group.name if group.components == ("",) else f"{group.name}_{component}"
            for group in self.groups
            for component in group.components
        ]

    def units(self):
        return [group.unit for group in self.groups for _ in group.components]

    def has(self, name):
        """Whether a group ``name`` is declared."""
        return name in self._starts

    def of_kind(self, kind):
        """The declared groups of ``kind``, in order."""
        return [group for group in self.groups if group.kind == kind]

    def describe_groups(self):
        return [{"name": g.name, "start": self._starts[g.name], "len": g.size} for g in self.groups]

    def describe_components(self):
        return [{"name": n, "unit": u} for n, u in zip(self.names(), self.units())]


XYZ = ("x", "y", "z")
WXYZ = ("w", "x", "y", "z")
ROTORS = ("1", "2", "3", "4")
SCALAR = ("",)


@dataclass(frozen=True)
class Parameter:
    """A runtime parameter: name, unit, default value, one-line description,
    and for a zero default the magnitude of a typical value (the golden
    points' random draws of it stay within +-scale / 2)."""

    name: str
    unit: str
    default: float
    description: str
    scale: float = 1.0


class Parameters:
    """Declared runtime parameters and their CasADi symbol vector."""

    def __init__(self, declared):
        self.declared = tuple(declared)
        names = [parameter.name for parameter in self.declared]
        if len(set(names)) != len(names):
            raise ValueError(f"parameter declared twice in {names}")
        self.symbol = ca.SX.sym("p", len(self.declared))
        self._index = {name: i for i, name in enumerate(names)}

    @property
    def size(self):
        return len(self.declared)

    def __getitem__(self, name):
        return self.symbol[self._index[name]]

    def vector(self, *names):
        return ca.vertcat(*[self[name] for name in names])

    def defaults(self):
        return [parameter.default for parameter in self.declared]
