"""The config: each default declared once, choices Hydra validates, seeds that follow `seed`,
and every bad value refused before any work with a message naming its key."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from tba import experiments, pipeline
from tba.config import CONF_DIR, ConfigError
from tba.schema import range_of, schema
from tba.evaluation import methods as methods_
from tba.validate import numeric_leaves, validate

# groups whose option files describe one choice each; scale (and experiment) files override,
# and so do mtrnn's variants (`mtrnn=paper`: the paper's training over the schema's defaults)
DESCRIBING = ("scene", "tool", "babble", "features")


def _leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def test_every_default_is_declared_once(make_cfg):
    tree = OmegaConf.structured(schema())
    for group in DESCRIBING:
        for path in sorted((Path(CONF_DIR) / group).glob("*.yaml")):
            values = OmegaConf.to_container(OmegaConf.load(path)) or {}
            for key, _ in _leaves(values):
                parent, _, leaf = f"{group}.{key}".rpartition(".")
                node = OmegaConf.select(tree, parent)
                assert leaf in node.keys(), f"{path}: {key} is not in the schema"
                assert OmegaConf.is_missing(node, leaf), \
                    f"{path.name}: {key} also has a default in the schema (tba/config.py)"


def test_every_schema_field_is_documented_where_it_is_declared():
    import inspect

    import tba.config

    schema_classes = [c for c in vars(tba.config).values() if dataclasses.is_dataclass(c) and isinstance(c, type)]
    method_settings = [c for m in methods_.builtin() for c in m.settings.values()]  # declared in the methods' modules
    assert method_settings, "the methods declare settings of their own (eval.gp_candidates, plan.replan_every, ...)"
    for cls in dict.fromkeys([*schema_classes, *method_settings]):
        source = Path(inspect.getsourcefile(cls)).read_text().splitlines()
        for f in dataclasses.fields(cls):
            line = next(i for i, text in enumerate(source) if text.strip().startswith(f"{f.name}:")
                        and any(t.startswith((f"class {cls.__name__}:", f"class {cls.__name__}("))
                                for t in source[:i]))
            documented = "#" in source[line] or source[line - 1].strip().startswith("#")
            nested = dataclasses.is_dataclass(f.type) or "Config" in str(f.type)
            assert documented or nested, f"{cls.__module__}.{cls.__name__}.{f.name} has no comment"


def test_every_number_in_the_config_has_an_allowed_range(make_cfg):
    for overrides in ((), ("features=som",), ("features=spatial",), ("tool=C",)):
        cfg = make_cfg(*overrides)
        missing = [k for k, _ in numeric_leaves(cfg) if range_of(k) is None]
        assert not missing, f"declare a range for these in tba/config.py (setting(default, RANGE)): {missing}"


def test_the_top_level_seed_drives_every_stage_unless_a_stage_seed_is_set(make_cfg):
    cfg = make_cfg("seed=3")
    assert (cfg.split.seed, cfg.features.seed, cfg.mtrnn.seed) == (3, 3, 3)
    cfg = make_cfg("seed=3", "features.seed=5")
    assert (cfg.split.seed, cfg.features.seed, cfg.mtrnn.seed) == (3, 5, 3)


@pytest.mark.parametrize("override,allowed", [("babble.select=some", "all, contact"),
                                              ("features.optimizer=sgd", "hf, adam"),
                                              ("mtrnn.tools_cs0=guess", "body, learn"),
                                              ("features.init=zeros", "sparse, xavier")])
def test_choices_are_enums_that_hydra_validates(make_cfg, override, allowed):
    with pytest.raises(ConfigCompositionException) as err:
        make_cfg(override)
    text = str(err.value) + str(err.value.__cause__)
    assert override.split("=")[0] in text and allowed in text


BAD = [
    (["seed=-1"], r"^seed must be >= 0, got -1"),
    (["features.n_features=0"], r"features\.n_features must be >= 1"),
    (["features.n_features=1000"], r"features\.n_features=1000 exceeds the image's 768 pixels"),
    (["features=som", "features.n_features=16"], r"features\.n_features=16 must equal features\.som\.rows"),
    (["features.hidden=[64,0]"], r"features\.hidden\[1\] must be >= 1"),
    (["tool.segments.0.length=1.5"], r"tool 'T' is too long for the desk"),
    (["tool.segments.0.angle=180"], r"tool 'T' passes through the arm"),
    (["tool.height=0.01"], r"tool 'T' reaches .* into the desk"),
    (["tool.height=0.3"], r"tool 'T' passes over the object"),
    (["tool.gray=2"], r"tool\.gray must be >= 0 and <= 1"),
    (["split.heldout_fraction=1.0"], r"split\.heldout_fraction must be > 0 and < 1"),
    (["split.heldout_fraction=0.9", "babble.sequences_per_pose=1"], r"holds out all 2 sequences"),
    (["mtrnn.prefix_steps=9"], r"mtrnn\.prefix_steps=9 leaves nothing to predict"),
    (["mtrnn.feedback=1.0"], r"mtrnn\.feedback must be >= 0 and < 1"),
    (["mtrnn.fast=0"], r"mtrnn\.fast must be >= 1"),
    (["mtrnn.body_sequences=7"], r"mtrnn\.body_sequences=7 does not divide among the 2 initial poses"),
    (["mtrnn.body_sequences=8", "mtrnn.body_motions=shared"], r"mtrnn\.body_sequences=8 sets the body's own babbling"),
    (["mtrnn.joint_weight=0"], r"mtrnn\.joint_weight must be > 0"),
    (["plan.elite=0"], r"plan\.elite must be >= 1"),
    (["babble.pose_low=[-2.0,0.4,-1.0]"], r"babble pose range \[-2.0, 0.2\] of shoulder_yaw leaves its joint range"),
    (["babble.initial_poses=[[0.0,1.0]]"], r"babble\.initial_poses\[0\] has 2 values"),
    (["babble.sample_period_s=0.015"], r"babble\.sample_period_s=0\.015 must be a whole number"),
    (["babble.samples=1"], r"babble\.samples must be >= 2"),
    (["scene.camera.width=0"], r"scene\.camera\.width must be >= 4"),
    (["scene.object.pos=[5.0,5.0]"], r"scene\.object\.pos=\[5\.0, 5\.0\] is off the desk"),
    (["scene.physics.timestep=0"], r"scene\.physics\.timestep must be >= 1e-05"),
    (["features.tools=[I,T]"], r"features\.tools must include 'bare'"),
    (["features.tools=[bare,I,I]"], r"features\.tools names a tool twice"),
    (["mtrnn.recognize_tools=[L,spoon]"], r"mtrnn\.recognize_tools names unknown tool 'spoon'; known tools: C, I, J"),
    (["mtrnn.pb_tools=[]"], r"mtrnn\.pb_tools is empty"),
    (["mtrnn.zero_cs0=true", "mtrnn.cs0_encoder=true"], r"mtrnn\.zero_cs0 and mtrnn\.cs0_encoder both"),
    (["mtrnn=gru", "mtrnn.cs0_encoder=true"], r"mtrnn\.cs0_encoder encodes the slow context's start, and mtrnn\.cell=gru has no"),
    (["mtrnn.residual=true", "mtrnn.displacement=true"], r"mtrnn\.residual and mtrnn\.displacement both"),
    (["features.hf.backtrack=1.0"], r"features\.hf\.backtrack must be > 1"),
    (["stage=plan_everything"], r"stage='plan_everything' is not a stage; choose one of babble, features"),
    (["tracking.uri=file:./mlruns"], r"tracking\.uri='file:\./mlruns' is not a store tba can use"),
]


@pytest.mark.parametrize("overrides,message", BAD, ids=[" ".join(o) for o, _ in BAD])
def test_a_bad_value_is_refused_before_any_work_naming_its_key(make_cfg, overrides, message, tmp_path):
    cfg = make_cfg(*overrides)
    with pytest.raises(ConfigError, match=message):
        validate(cfg)
    assert not Path(cfg.paths.cache).exists()


def test_the_schema_keeps_no_default_that_a_scene_file_sets():
    tree = OmegaConf.structured(schema())
    assert OmegaConf.is_missing(tree.scene.camera, "fovy") and OmegaConf.is_missing(tree.scene.object, "gray")
    assert OmegaConf.is_missing(tree.tool, "segments")


EXPERIMENTS = {  # experiment -> what it must set
    "fig10_12": {"stage": "features"},
    "fig13": {"stage": "tools", "babble.select": "all"},
    "fig14": {"stage": "tools", "babble.select": "contact"},
    "fig15_16": {"stage": "tools", "babble.select": "contact"},
    "fig17": {"stage": "evaluate"},
    "fig17_best": {"stage": "evaluate", "features.kind": "spatial", "mtrnn.cell": "gru", "mtrnn.tools_body": "tuned",
                   "plan.space": "motion"},
    "fig18_22": {"stage": "evaluate", "eval.object_offset": [0.0, 0.18]},
    "fig23": {"stage": "evaluate"},
    "babble_amount": {"stage": "evaluate"},
    "forward_model": {"stage": "evaluate", "eval.methods": ["plan", "none", "nearest", "outcome_gp"]},
}


def test_the_experiment_files_are_the_registrys_experiments_and_each_has_a_condition_here():
    registry = sorted([*experiments.PAPER, *experiments.STUDIES])
    assert sorted(p.stem for p in (Path(CONF_DIR) / "experiment").glob("*.yaml")) == registry == sorted(EXPERIMENTS)


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
def test_every_experiment_composes_validates_and_sets_its_condition(make_cfg, name):
    cfg = make_cfg(f"experiment={name}", "scale=paper")
    validate(cfg)
    for key, value in EXPERIMENTS[name].items():
        got = OmegaConf.select(cfg, key)
        assert (OmegaConf.to_container(got) if OmegaConf.is_config(got) else getattr(got, "value", got)) == value
    assert cfg.babble.sequences_per_pose == 75  # the scale still applies under an experiment
    assert cfg.experiment_name == name  # what its runs are tagged with


def test_fig17_runs_every_default_method_and_re_planning(make_cfg):
    methods = list(make_cfg("experiment=fig17").eval.methods)
    assert methods == [*methods_.defaults(), "replan"]  # a new default method is not left out of the report


def test_fig23_is_fig17s_evaluation_so_it_reuses_it_from_the_cache(make_cfg):
    for scale in ("tiny", "paper"):
        fig17, fig23 = make_cfg("experiment=fig17", f"scale={scale}"), make_cfg("experiment=fig23", f"scale={scale}")
        assert fig23.experiment_name == "fig23"
        assert pipeline.key("evaluate", fig23) == pipeline.key("evaluate", fig17)


def test_an_unknown_experiment_lists_the_known_ones(make_cfg):
    with pytest.raises(ConfigCompositionException, match="fig17"):
        make_cfg("experiment=fig99")


@pytest.mark.parametrize("recipe", sorted(p.stem for p in (Path(CONF_DIR) / "mtrnn").glob("*.yaml")))
def test_every_body_recipe_composes_validates_and_changes_only_mtrnn_settings(make_cfg, recipe):
    cfg, default = make_cfg(f"mtrnn={recipe}", "scale=paper"), make_cfg("scale=paper")
    validate(cfg)
    changed = {k for (k, v), (_, w) in zip(_leaves(OmegaConf.to_container(cfg)), _leaves(OmegaConf.to_container(default)))
               if v != w}
    assert all(k.startswith("mtrnn.") for k in changed), changed
    assert (recipe == "default") == (not changed)  # a recipe file that changes nothing is no recipe
