"""The intent model's configuration file (config/intent_model.yaml): model,
data and training sections, every key checked (unknown keys are errors)."""

import copy
import dataclasses

import yaml

from sorts.intent.model import ModelConfig
from sorts.paths import config_path


@dataclasses.dataclass
class DataConfig:
    folder: str = "data/generated"
    train_stride: int = 2
    eval_stride: int = 5
    goal_dropout: float = 0.15
    neighbour_dropout: float = 0.1
    max_train_windows: int = 1000000
    max_val_windows: int = 20000


@dataclasses.dataclass
class TrainConfig:
    seed: int = 1
    threads: int = 2
    batch_size: int = 512
    learning_rate: float = 0.002
    weight_decay: float = 0.0
    lr_decay: float = 0.7
    epochs: int = 40
    steps_per_epoch: int = 1000
    patience: int = 4
    best_of: int = 6
    beta: float = 1.0
    best_of_weight: float = 1.0
    val_samples: int = 20
    max_minutes: float = 22.0


@dataclasses.dataclass
class IntentConfig:
    model: ModelConfig = dataclasses.field(default_factory=ModelConfig)
    data: DataConfig = dataclasses.field(default_factory=DataConfig)
    train: TrainConfig = dataclasses.field(default_factory=TrainConfig)

    def as_dict(self):
        return dataclasses.asdict(self)


def _section(cls, values, name, source):
    values = values or {}
    if not isinstance(values, dict):
        raise ValueError("%s: section '%s' must be a mapping" % (source, name))
    known = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError("%s: unknown key(s) in '%s': %s" % (source, name, ", ".join(unknown)))
    out = cls()
    for key, value in values.items():
        default = getattr(out, key)
        try:
            value = type(default)(value)
        except (TypeError, ValueError):
            raise ValueError("%s: %s.%s must be a %s, got %r" % (source, name, key, type(default).__name__, value))
        setattr(out, key, value)
    return out


def from_dict(values, source="<dict>"):
    values = copy.deepcopy(values or {})
    unknown = sorted(set(values) - {"model", "data", "train"})
    if unknown:
        raise ValueError("%s: unknown section(s): %s" % (source, ", ".join(unknown)))
    cfg = IntentConfig(_section(ModelConfig, values.get("model"), "model", source),
                       _section(DataConfig, values.get("data"), "data", source),
                       _section(TrainConfig, values.get("train"), "train", source))
    if cfg.model.history < 3 or cfg.model.horizon < 1:
        raise ValueError("%s: model.history must be >= 3 and model.horizon >= 1" % source)
    return cfg


def load(path=None):
    path = path or config_path("intent_model.yaml")
    try:
        with open(path) as f:
            values = yaml.safe_load(f)
    except OSError as e:
        raise ValueError("cannot read %s: %s" % (path, e.strerror)) from None
    except yaml.YAMLError as e:
        raise ValueError("%s: not valid YAML: %s" % (path, e)) from None
    return from_dict(values, path)
