"""A scene: every parameter of a run, in the paper's units, from a TOML file.

Each [section] of the file is a dataclass with the paper's values as
defaults (the paper's values); a missing file or section means the defaults.
Unknown keys and out-of-range values raise ParameterError naming the key.
"""

import math
import tomllib
from dataclasses import asdict, dataclass, field, fields
from functools import cached_property
from pathlib import Path

from ..errors import ParameterError
from .memory import check_grain_memory
from .params import ContactParameters, GrainParameters, check_list, check_number
from .units import PaperUnits, acoustic_speed, acoustic_time, contact_law, disk_masses, grain_diameters
from .walls import ABSORBING_RULES, SIDES, absorbing_wall


@dataclass(frozen=True)
class RollingParameters:
    """Weak rolling resistance (paper Sec. 2.4 names it, gives no law or value): off unless asked."""

    enabled: bool = False
    k_over_kn: float = 0.5  # rolling spring / Kn
    gamma_over_gamman: float = 0.5  # rolling dashpot / gamma_n
    mu: float = 0.01  # rolling torque cap / (R_eff F_n)

    def __post_init__(self):
        _check_bool("rolling.enabled", self.enabled)
        check_number("rolling.k_over_kn", self.k_over_kn, low=0.0)
        check_number("rolling.gamma_over_gamman", self.gamma_over_gamman, low=0.0)
        check_number("rolling.mu", self.mu, low=0.0)


@dataclass(frozen=True)
class WallParameters:
    mass_fraction: float = 0.01  # mobile wall mass / M* (paper: about M*/100)
    # soft absorbing walls (Sec. 2.7); the right wall emits the signals and stays stiff
    absorbing: tuple = ("left", "bottom")
    absorbing_rule: str = "longest_mode"

    def __post_init__(self):
        check_number("walls.mass_fraction", self.mass_fraction, low=0.0, low_open=True)
        object.__setattr__(self, "absorbing", check_list("walls.absorbing", self.absorbing))
        for side in self.absorbing:
            if side not in SIDES or side == "right":
                raise ParameterError(f"walls.absorbing = {list(self.absorbing)!r}: sides among left, bottom, top")
        if self.absorbing_rule not in ABSORBING_RULES:
            raise ParameterError(
                f"walls.absorbing_rule = {self.absorbing_rule!r}: must be one of {', '.join(ABSORBING_RULES)}"
            )


@dataclass(frozen=True)
class PrepareParameters:
    gas_fraction: float = 0.5  # packing fraction of the initial gas
    gravity: float = 0.01  # along the diagonal towards the bottom-left, in p* L* / M*
    damping: float = 1.0  # viscous damping while compressing, per t* (off in the final state)
    # motionless: E_kin below this fraction of the kinetic energy of the biaxial
    # test's own affine motion, 1/2 M* (strain_rate L)^2 / 3
    kinetic_threshold: float = 0.1
    check_interval: float = 0.5  # t* between motion checks
    max_time: float = 500.0  # t*: a packing not at rest by then is an error

    def __post_init__(self):
        check_number("prepare.gas_fraction", self.gas_fraction, low=0.05, high=0.7)
        check_number("prepare.gravity", self.gravity, low=0.0)
        check_number("prepare.damping", self.damping, low=0.0)
        check_number("prepare.kinetic_threshold", self.kinetic_threshold, low=0.0, low_open=True)
        check_number("prepare.check_interval", self.check_interval, low=0.0, low_open=True)
        check_number("prepare.max_time", self.max_time, low=0.0, low_open=True)


MODES = ("compression", "extension")


@dataclass(frozen=True)
class BiaxialParameters:
    mode: str = "compression"
    strain_rate: float = 2e-5  # per t*
    checkpoint_strain: float = 1e-5  # strain between checkpoints
    max_strain: float = 0.01
    samples_per_checkpoint: int = 20  # time-series rows between two checkpoints
    top_absorbing: bool = False  # the moving top wall soft too (walls.absorbing may also say so)

    def __post_init__(self):
        if self.mode not in MODES:
            raise ParameterError(f"biaxial.mode = {self.mode!r}: must be one of {', '.join(MODES)}")
        check_number("biaxial.strain_rate", self.strain_rate, low=0.0, low_open=True, high=1e-2)
        check_number("biaxial.checkpoint_strain", self.checkpoint_strain, low=0.0, low_open=True)
        check_number("biaxial.max_strain", self.max_strain, low=0.0, low_open=True, high=0.5)
        if not isinstance(self.samples_per_checkpoint, int) or self.samples_per_checkpoint < 1:
            raise ParameterError(
                f"biaxial.samples_per_checkpoint = {self.samples_per_checkpoint!r}: must be an integer >= 1"
            )
        _check_bool("biaxial.top_absorbing", self.top_absorbing)


def _check_bool(name, value):
    if not isinstance(value, bool):
        raise ParameterError(f"{name} = {value!r}: must be true or false")


@dataclass(frozen=True)
class Scene:
    grains: GrainParameters = field(default_factory=lambda: GrainParameters(n_grains=32 * 32))
    contact: ContactParameters = field(default_factory=ContactParameters)
    rolling: RollingParameters = field(default_factory=RollingParameters)
    walls: WallParameters = field(default_factory=WallParameters)
    prepare: PrepareParameters = field(default_factory=PrepareParameters)
    biaxial: BiaxialParameters = field(default_factory=BiaxialParameters)
    units: PaperUnits = field(default_factory=PaperUnits)

    def __post_init__(self):
        check_grain_memory(self.grains.n_grains, lammps=False)  # before its arrays are made
        _ = self.law  # the timestep against the stability limit, now

    # derived once: a frozen scene does not change (cached_property writes __dict__ directly)
    @cached_property
    def diameters(self):
        return grain_diameters(self.grains, self.units)

    @cached_property
    def masses(self):
        return disk_masses(self.diameters, self.units)

    @cached_property
    def law(self):
        """The grain contact law of the biaxial test (friction mu)."""
        return contact_law(self.contact, self.masses, self.units)

    @property
    def acoustic_time(self):
        return acoustic_time(self.law.kn, self.units)

    def absorbing_wall(self):
        """(stiffness, damping) of the soft walls."""
        return absorbing_wall(self.law.kn, self.grains.n_grains, float(self.masses.mean()), self.walls.absorbing_rule)

    def wall_contact(self, side):
        """(kn, gamman) of a wall's contacts: soft and damped if absorbing, else the grains' own."""
        if side in self.absorbing_sides:
            return self.absorbing_wall()
        return self.law.kn, self.law.gamma_n

    @property
    def absorbing_sides(self):
        sides = set(self.walls.absorbing)
        if self.biaxial.top_absorbing:
            sides.add("top")
        return tuple(s for s in SIDES if s in sides)

    @property
    def wall_mass(self):
        return self.walls.mass_fraction * self.units.m_star

    def derived(self):
        """Numbers that follow from the parameters, for `granacoustics scene --print`."""
        law, t_a = self.law, self.acoustic_time
        side = math.sqrt(self.units.m_star / self.units.rho_star / 0.84)  # a dense 2D packing
        k_soft, gamma_soft = self.absorbing_wall()
        checkpoint_time = self.biaxial.checkpoint_strain / self.biaxial.strain_rate
        return {
            "L*": self.units.length,
            "t*": self.units.time,
            "v_a": acoustic_speed(law.kn, self.units),
            "t_a": t_a,
            "t*/t_a": self.units.time / t_a,
            "mean diameter": float(self.diameters.mean()),
            "gamma_n": law.gamma_n,
            "contact time t_c": law.contact_time,
            "timestep": law.timestep,
            "timestep / t_a": law.timestep / t_a,
            "stability limit": law.stable_timestep,
            "wall mass": self.wall_mass,
            "absorbing wall stiffness": k_soft,
            "absorbing wall damping": gamma_soft,
            "wall velocity (for a side of about {:.3g} L*)".format(side): self.biaxial.strain_rate * side,
            "steps per checkpoint": int(round(checkpoint_time / law.timestep)),
            "checkpoints to max_strain": int(round(self.biaxial.max_strain / self.biaxial.checkpoint_strain)),
        }

    def differences(self, other):
        """{"section.key": (this value, other's)} for every key where the two scenes differ."""
        found = {}
        for section in SECTIONS:
            mine, theirs = asdict(getattr(self, section)), asdict(getattr(other, section))
            found.update({f"{section}.{key}": (mine[key], theirs[key]) for key in mine if mine[key] != theirs[key]})
        return found

    def to_toml(self):
        """The resolved scene as TOML text (reads back to the same Scene)."""
        lines = []
        for section in SECTIONS:
            lines.append(f"[{section}]")
            for name, value in asdict(getattr(self, section)).items():
                lines.append(f"{name} = {_toml_value(value)}")
            lines.append("")
        return "\n".join(lines)


SECTIONS = {
    "grains": GrainParameters,
    "contact": ContactParameters,
    "rolling": RollingParameters,
    "walls": WallParameters,
    "prepare": PrepareParameters,
    "biaxial": BiaxialParameters,
    "units": PaperUnits,
}


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def scene_from_dict(data):
    """A Scene from nested dicts (a parsed TOML file), refusing unknown sections and keys."""
    sections = {}
    for section, values in data.items():
        if section not in SECTIONS:
            raise ParameterError(f"{section}: unknown section (allowed: {', '.join(SECTIONS)})")
        if not isinstance(values, dict):
            raise ParameterError(f"{section}: must be a table [{section}]")
        allowed = [f.name for f in fields(SECTIONS[section])]
        for key in values:
            if key not in allowed:
                raise ParameterError(f"{section}.{key}: unknown key (allowed: {', '.join(allowed)})")
        try:
            sections[section] = SECTIONS[section](**values)
        except ParameterError as err:
            message = str(err)
            # name the key with its section, as it is written in the file
            raise ParameterError(message if message.startswith(f"{section}.") else f"{section}.{message}") from None
    if "grains" not in sections:
        sections["grains"] = GrainParameters(n_grains=32 * 32)
    return Scene(**sections)


def read_toml(key, path):
    """The table of a TOML file; ParameterError naming `key` (scene, plan) and the path if
    it cannot be read or is not TOML."""
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ParameterError(f"{key} = {path}: no such file") from None
    except OSError as err:
        raise ParameterError(f"{key} = {path}: cannot be read ({err.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ParameterError(f"{key} = {path}: not valid TOML: {err}") from None


def load_scene(path=None, overrides=None):
    """The scene of a TOML file (defaults without one), with {section: {key: value}} overrides."""
    data = {} if path is None else read_toml("scene", path)
    for section, values in (overrides or {}).items():
        table = data.setdefault(section, {})
        if isinstance(table, dict):  # anything else is refused below, by its name
            table.update(values)
    return scene_from_dict(data)


SCENE_FILE = "scene.toml"  # the scene a run's directory was made with, beside its outputs


def load_run_scene(directory):
    """The scene a run's directory (prepare's, biaxial's, a pipeline's) was made with."""
    return load_scene(Path(directory) / SCENE_FILE)


def save_scene(scene, path):
    Path(path).write_text(scene.to_toml())
