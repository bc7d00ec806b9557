"""`make reproduce` at tiny scale (every experiment, two seeds) and the report built from
its MLflow store: the same commands a user runs, as subprocesses with no standard input."""

from __future__ import annotations

import functools
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import mlflow
import numpy as np
import pandas as pd
import pytest
import yaml

from tba import tracking
from tba.evaluation import ladder
from tba.experiments import PAPER
from tba.report.intervals import bounds

# the whole `make reproduce` at tiny scale and five reports: about 6 minutes on 2 cores
pytestmark = pytest.mark.slow

SEEDS = (1, 2)
# the tiny scale as a user gets it: Fig. 14's contact-only babbling babbles more at this scale
# by the scale's own config (conf/scale_experiment/tiny_fig14.yaml), not by overrides here
TINY = ("scale=tiny", "babble.workers=1")


def run(cwd: Path, env: dict, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=cwd, env={**os.environ, **env}, capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=timeout)


def tba(cwd: Path, env: dict, *args: str) -> subprocess.CompletedProcess:
    return run(cwd, env, "-m", "tba.cli", *args, f"hydra.run.dir={cwd / 'outputs'}",
               f"hydra.sweep.dir={cwd / 'multirun'}")


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """Every experiment of the paper for two seeds at tiny scale, as `make reproduce` runs them."""
    tmp = tmp_path_factory.mktemp("reproduce")
    env = {"MLFLOW_TRACKING_URI": f"sqlite:///{tmp / 'mlflow.db'}", "TBA_CACHE_DIR": str(tmp / "cache")}
    out = run(tmp, env, "-m", "tba.reproduce", "--seeds", ",".join(map(str, SEEDS)), "--no-report", "--workers", "2", *TINY,
              f"hydra.sweep.dir={tmp / 'multirun'}")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    return tmp, env, out.stdout


def _runs(env: dict) -> list:
    client = mlflow.MlflowClient(tracking_uri=env["MLFLOW_TRACKING_URI"])
    return client.search_runs([client.get_experiment_by_name("tba").experiment_id], max_results=50_000)


@pytest.mark.parametrize("experiment", sorted(PAPER))
def test_every_experiment_runs_at_tiny_scale_for_every_seed_and_extractor(store, experiment):
    _, env, _ = store
    primary = [r for r in _runs(env) if r.data.tags.get("tba.experiment") == experiment
               and r.data.tags.get("tba.stage") == r.data.params.get("stage")]
    got = sorted((r.data.tags["tba.features"], int(r.data.tags["tba.seed"])) for r in primary)
    assert got == sorted((f, s) for f in PAPER[experiment].features for s in SEEDS)
    assert all(r.info.status == "FINISHED" and r.data.tags["tba.scale"] == "tiny" and r.data.metrics
               for r in primary)


def test_reproduce_prints_a_line_as_each_job_starts_and_ends_and_one_per_seed(store):
    stdout = store[2]
    # per seed: dnn_vs_som's 4 jobs, best's 1 and paper_dnn's 5, the first alone and then one
    # experiment a job; a line as each starts and one as it ends
    from tba import reproduce

    assert len(reproduce.FIRST) + len(reproduce.QUEUE) == 10
    assert stdout.count("[sweep] job ") == 2 * 10 * len(SEEDS)
    assert re.search(r"\[sweep\] job 1/1 completed in \d+m\d\ds: .*experiment=fig17.*features=som", stdout)
    assert all(re.search(rf"\[reproduce\] seed {s} done in \d+m\d\ds", stdout) for s in SEEDS)


@pytest.mark.parametrize("workers", [1, 3])
def test_one_or_three_workers_give_the_report_numbers_two_workers_give(store, tmp_path, workers):
    # every job computes on the config's one thread, so the schedule cannot move a number (with
    # the threads it once handed out, the tiny pipeline's goals landed up to 10 px apart)
    env = {"MLFLOW_TRACKING_URI": f"sqlite:///{tmp_path / 'mlflow.db'}", "TBA_CACHE_DIR": str(tmp_path / "cache")}
    out = run(tmp_path, env, "-m", "tba.reproduce", "--seeds", str(SEEDS[0]), "--no-report", "--workers", str(workers),
              *TINY, f"hydra.sweep.dir={tmp_path / 'multirun'}")
    assert out.returncode == 0 and f"on {workers} worker" in out.stdout, out.stdout[-3000:] + out.stderr[-3000:]
    numbers = {}
    for name, (cwd, e) in {"mine": (tmp_path, env), "two": (store[0], store[1])}.items():
        got = tba(cwd, e, "stage=report", f"report.name={name}", f"report.root={tmp_path / 'reports'}",
                  f"report.seeds=[{SEEDS[0]}]")
        assert got.returncode == 0, got.stderr[-3000:]
        nums = pd.read_csv(tmp_path / "reports" / name / "numbers.csv")
        cols = ["figure", "quantity", "features", "seed", "value"]
        numbers[name] = nums[cols].sort_values(cols[:4]).reset_index(drop=True)
    assert len(numbers["mine"]) > 100
    pd.testing.assert_frame_equal(numbers["mine"], numbers["two"], check_exact=True)


def report(store, *overrides: str, name: str = "t") -> tuple[subprocess.CompletedProcess, Path]:
    tmp, env, _ = store
    out = tba(tmp, env, "stage=report", f"report.name={name}", f"report.root={tmp / 'reports'}", *overrides)
    return out, tmp / "reports" / name


def test_the_report_draws_every_figure_and_its_numbers_are_the_mlflow_metrics(store):
    out, folder = report(store)
    assert out.returncode == 0, out.stderr[-3000:]
    readme = (folder / "README.md").read_text()
    shown = re.findall(r"!\[[^]]*\]\((figures/[^)]+)\)", readme)
    expected = {"fig12_features.png", "fig13_14_pb_pca.png", "fig15_pb_all_tools.png", "fig16_pb_centroids.png",
                "fig15_16_pb_variance.png", "fig17_success_vs_radius.png", "fig17_success_per_tool.png",
                "fig22_methods.png", "fig10_som_reference_vectors.png",
                "fig23_trajectories.png", *(f"fig18_21_filmstrip_{t}.png" for t in ("bare", "I", "T", "L", "J", "Y", "C")),
                *(f"fig22_untrained_start_{t}.png" for t in ("T", "L", "Y"))}
    assert expected <= {Path(s).name for s in shown}
    assert all((folder / s).stat().st_size > 1000 for s in shown)
    # the configs name the cache and the store as the README does, without this machine's paths
    configs = (folder / "configs.yaml").read_text()
    assert str(store[0]) not in configs and "paths.cache: cache" in configs and "tracking.uri: sqlite:mlflow.db" in configs
    nums = pd.read_csv(folder / "numbers.csv")
    client = mlflow.MlflowClient(store[1]["MLFLOW_TRACKING_URI"])
    from_metrics = nums[~nums.source.str.startswith("tables/")]  # the rest are computed from a run's tables
    tables = functools.lru_cache(maxsize=None)(lambda run_id: tracking.run_metrics(client, run_id))
    # the comparisons on the goals, from the fig17 runs' per-goal tables
    assert {"dnn_minus_som.plan.all.r4.p", "unseen_minus_trained.plan.r4.diff_lo"} <= \
        set(nums[nums.source.str.startswith("tables/goals.csv")].quantity)
    assert len(from_metrics) > 100 and set(nums.seed) == set(SEEDS)
    # what PB is asked to explain, before and after, for all babbling (checked against MLflow below)
    assert {"residual.before.tool_share", "residual.after.tool_share", "residual.before.tool_share_chance"} <= \
        set(nums[nums.figure == "fig13"].quantity)
    for row in from_metrics.itertuples():
        assert tables(row.run_id)[row.source] == pytest.approx(row.value, rel=1e-12)
    # the summary is the mean over seeds of those numbers, and the claims table names every figure
    summary = pd.read_csv(folder / "summary.csv")
    r = summary[(summary.figure == "fig17") & (summary.quantity == "plan.success.all.r4") & (summary.features == "dnn")]
    per_seed = nums[(nums.figure == "fig17") & (nums.quantity == "plan.success.all.r4") & (nums.features == "dnn")].value
    assert r["mean"].iloc[0] == pytest.approx(per_seed.mean())
    # Student-t over the two seeds on the logit scale, from the printed table: t(0.975, 1 df) = 12.706,
    # sd/sqrt(2) = |a - b| / 2 there, mapped back into (0, 1)
    y = np.log(per_seed.clip(1e-3, 1 - 1e-3) / (1 - per_seed.clip(1e-3, 1 - 1e-3))).to_numpy()
    half = 12.7062 * abs(y[0] - y[1]) / 2
    lo, hi = 1 / (1 + np.exp(-(y.mean() - half))), 1 / (1 + np.exp(-(y.mean() + half)))
    m = r["mean"].iloc[0]
    assert (r.lo.iloc[0], r.hi.iloc[0]) == pytest.approx((min(lo, m), max(hi, m)), abs=1e-4)
    ranges = summary.quantity.map(bounds)  # every interval inside its quantity's range
    assert (summary.lo.isna() | (summary.lo >= ranges.str[0])).all()
    assert (summary.hi.isna() | (summary.hi <= ranges.str[1])).all()
    claims = pd.read_csv(folder / "claims.csv", keep_default_na=False)  # "n/a" is a verdict, not a missing value
    assert set(claims.figure) == set(PAPER) and set(claims.holds) <= {"yes", "no", "n/a"}
    assert claims.threshold.notna().all() and claims.test.notna().all()  # what decides each claim, stated
    # the report is also a run of its own: its files as artifacts, tagged with the runs it read
    runs = client.search_runs([client.get_experiment_by_name("tba").experiment_id],
                              "tags.`tba.stage` = 'report' and attributes.status = 'FINISHED'", order_by=["start_time DESC"])
    rep = runs[0]
    logged = {a.path for a in client.list_artifacts(rep.info.run_id, "report")}
    logged |= {a.path for a in client.list_artifacts(rep.info.run_id, "report/figures")}
    assert {"report/README.md", "report/claims.csv", "report/numbers.csv",
            "report/figures/fig17_success_vs_radius.png"} <= logged
    assert set(rep.data.tags["tba.report_runs"].split()) == set(nums.run_id)
    assert rep.data.metrics["report.claims_hold"] == (claims.holds == "yes").sum()
    assert readme.index("## Summary") < readme.index("## The paper's claims here")
    # link (b) rung by rung: the forward-model ladder of every fig17 run, in the summary's chain
    assert {f"ladder.{r}.moved_x_stays.all" for r in ladder.RUNGS} <= set(nums[nums.figure == "fig17"].quantity)
    assert "Link (b) rung by rung" in readme and "`reference`" in readme
    for fig in PAPER:  # every figure's runs are listed with their ids
        ids = nums[nums.figure == fig].run_id.unique()
        assert len(ids) == len(SEEDS) * len(PAPER[fig].features) and all(i in readme for i in ids)
    assert "## Wall-clock time per stage" in readme and "| features | dnn |" in readme
    configs = yaml.safe_load((folder / "configs.yaml").read_text())  # the configs behind the figures
    assert configs["common"]["babble.samples"] == "10"  # the tiny scale's, shared by every run
    assert len(configs["per_run"]) == nums.run_id.nunique()
    assert {c["experiment_name"] for c in configs["per_run"].values()} == set(PAPER)
    assert "Missing runs" not in readme


def test_the_report_names_missing_runs(store):
    out, folder = report(store, f"report.seeds=[{SEEDS[0]},7]", name="missing")
    assert out.returncode == 0, out.stderr[-3000:]
    readme = (folder / "README.md").read_text()
    assert "## Missing runs" in readme
    for e, exp in PAPER.items():
        for f in exp.features:
            assert f"{e} features={f} seed=7: no run" in readme
    assert "missing: fig17 features=som seed=7" in out.stdout


def copied_store(store, tmp_path) -> dict:
    """The environment of a copy of the shared store's MLflow database under tmp_path, for a test
    that adds runs (the artifacts stay where the copied store says they are)."""
    tmp, env, _ = store
    db = tmp_path / "mlflow.db"
    shutil.copyfile(tmp / "mlflow.db", db)
    return {**env, "MLFLOW_TRACKING_URI": f"sqlite:///{db}"}


def test_a_report_over_two_commits_is_refused_unless_one_is_chosen_or_mixing_is_asked(store, tmp_path):
    env2 = copied_store(store, tmp_path)
    client = mlflow.MlflowClient(env2["MLFLOW_TRACKING_URI"])
    exp = client.get_experiment_by_name("tba")
    target = [r for r in client.search_runs([exp.experiment_id]) if r.data.tags.get("tba.experiment") == "fig17"
              and r.data.tags.get("tba.stage") == "evaluate" and r.data.tags.get("tba.seed") == str(SEEDS[0])]
    for r in target:
        client.set_tag(r.info.run_id, "tba.git_commit", "0123456789abcdef")
    common = (f"report.root={tmp_path / 'reports'}",)
    refused = tba(tmp_path, env2, "stage=report", "report.name=mixed", *common)
    assert refused.returncode == 2 and "several commits" in refused.stderr and "report.commit=" in refused.stderr
    assert "Traceback" not in refused.stderr and not (tmp_path / "reports" / "mixed").exists()
    mixed = tba(tmp_path, env2, "stage=report", "report.name=mixed", "report.allow_mixed_commits=true", *common)
    assert mixed.returncode == 0, mixed.stderr[-3000:]
    assert "runs are of several commits" in (tmp_path / "reports" / "mixed" / "README.md").read_text()
    one = tba(tmp_path, env2, "stage=report", "report.name=one", "report.commit=0123456", *common)
    assert one.returncode == 0, one.stderr[-3000:]
    text = (tmp_path / "reports" / "one" / "README.md").read_text()
    assert "commit 0123456789abcdef" in text and f"fig10_12 features=dnn seed={SEEDS[0]}: no run" in text


def test_a_planning_sweep_reruns_only_planning_and_evaluation(store):
    tmp, env, _ = store
    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    out = tba(tmp, env, "-m", "--config-dir", str(sweeps), "--config-name", "planning", "plan.iterations=0,3",
              "plan.restarts=1", *TINY, f"seed={SEEDS[0]}")
    assert out.returncode == 0, out.stderr[-3000:]
    client = mlflow.MlflowClient(env["MLFLOW_TRACKING_URI"])
    exp = client.get_experiment_by_name("tba")
    parent = [r for r in client.search_runs([exp.experiment_id], order_by=["attributes.start_time DESC"])
              if r.data.tags.get("tba.multirun") == "parent"][0]
    mine = [r for r in client.search_runs([exp.experiment_id])
            if r.info.start_time >= parent.info.start_time and "tba.cache_hit" in r.data.tags]
    hits = pd.DataFrame([{"stage": r.data.tags["tba.stage"], "hit": r.data.tags["tba.cache_hit"] == "true"}
                         for r in mine])
    upstream = hits[hits.stage.isin(["babble", "features", "body", "tools"])]
    assert len(upstream) >= 2 and upstream.hit.all()  # nothing re-babbled or retrained
    for stage in ("generate", "evaluate"):
        assert (~hits[hits.stage == stage].hit).sum() == 2  # one new plan and evaluation per setting


def test_a_report_of_an_empty_store_says_what_to_run(tmp_path):
    env = {"MLFLOW_TRACKING_URI": f"sqlite:///{tmp_path / 'mlflow.db'}"}
    out = tba(tmp_path, env, "stage=report", f"report.root={tmp_path / 'reports'}")
    assert out.returncode == 2 and "make reproduce" in out.stderr and "Traceback" not in out.stderr


def test_the_babble_amount_sweep_gets_its_table_and_figure_in_the_report(store, tmp_path):
    env2 = copied_store(store, tmp_path)
    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    # 2 initial poses at tiny scale: 8 and 12 sequences are 4 and 6 per pose
    out = tba(tmp_path, env2, "-m", "--config-dir", str(sweeps), "--config-name", "babble_amount",
              "mtrnn.body_sequences=8,12", "eval.tools=[bare,T]", *TINY, f"seed={SEEDS[0]}")
    assert out.returncode == 0, out.stderr[-3000:]
    done = tba(tmp_path, env2, "stage=report", "report.name=amount", f"report.root={tmp_path / 'reports'}")
    assert done.returncode == 0, done.stderr[-3000:]
    folder = tmp_path / "reports" / "amount"
    table = pd.read_csv(folder / "babble_amount.csv")
    assert sorted(table.sequences) == [8, 12]
    client = mlflow.MlflowClient(env2["MLFLOW_TRACKING_URI"])
    for _, row in table.iterrows():  # the success rates are the primary runs' own metrics
        metrics = tracking.run_metrics(client, row.run_id)
        assert metrics["eval.paper.success.all.r4"] == pytest.approx(row["paper planner r4"])
    assert (table.body_s > 0).all() and (folder / "figures" / "babble_amount.png").stat().st_size > 1000
    readme = (folder / "README.md").read_text()
    assert "## How much babbling the body needs" in readme and "![babble_amount.png]" in readme
    assert str(tmp_path) not in readme  # the store is named without a machine path


def test_the_forward_model_sweep_gets_one_row_per_recipe_with_its_fidelity_and_success(store, tmp_path):
    env2 = copied_store(store, tmp_path)
    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    out = tba(tmp_path, env2, "-m", "--config-dir", str(sweeps), "--config-name", "forward_model", "features=dnn",
              "mtrnn=default,zero_cs0", "eval.tools=[bare,T]", *TINY, f"seed={SEEDS[0]}")
    assert out.returncode == 0, out.stderr[-3000:]
    folder = tmp_path / "fm"
    done = subprocess.run([sys.executable, "-m", "tba.report.forward_model", "--scale", "tiny", "--out", str(folder)],
                          cwd=tmp_path, env={**os.environ, **env2}, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    table = pd.read_csv(folder / "forward_model.csv")
    assert sorted(table.recipe) == ["default", "zero_cs0"] and set(table.features) == {"dnn"}
    client = mlflow.MlflowClient(env2["MLFLOW_TRACKING_URI"])
    for _, row in table.iterrows():  # each number is its own run's metric
        metrics = tracking.run_metrics(client, row.run_id)
        assert metrics["eval.chain.fidelity_px.all"] == pytest.approx(row.link_b_px)
        assert metrics["eval.nearest.success.all.r4"] == pytest.approx(row["nearest r4"])
        tool = row.worst_tool  # the worst tool's ratio is that tool's own link (b) over its "stays"
        assert row.worst_tool_ratio == pytest.approx(metrics[f"eval.chain.fidelity_px.{tool}"]
                                                     / metrics[f"eval.chain.fidelity_baseline_px.{tool}"])
    assert table.link_b_px.nunique() == 2 and (table.body_train_min > 0).all()  # two bodies, each trained
    assert (folder / "figures" / "forward_model.png").stat().st_size > 1000
    assert "| zero_cs0 |" in (folder / "README.md").read_text()
    # a row of a store not read here (an earlier session's) is kept, in its place, unless --fresh;
    # one of a recipe this store reran (on other seeds, of what the name meant then) is replaced
    earlier = table.iloc[[0]].assign(run_id="run-of-another-store", recipe="paper", seed=9)
    stale = table.iloc[[0]].assign(run_id="run-of-an-older-default", recipe="default", seed=8)
    pd.concat([table, earlier, stale]).to_csv(folder / "forward_model.csv", index=False)
    again = lambda *extra: subprocess.run([sys.executable, "-m", "tba.report.forward_model", "--scale", "tiny",  # noqa
                                           "--out", str(folder), *extra], cwd=tmp_path, env={**os.environ, **env2},
                                          capture_output=True, text=True, timeout=600)
    assert again().returncode == 0
    kept = pd.read_csv(folder / "forward_model.csv")
    assert list(kept.recipe) == ["default", "paper", "zero_cs0"] and kept.run_id.iloc[1] == "run-of-another-store"
    assert "1 of them kept from the previous" in (folder / "README.md").read_text()
    assert again("--fresh").returncode == 0
    assert sorted(pd.read_csv(folder / "forward_model.csv").recipe) == ["default", "zero_cs0"]


RAKE = ("name: rake\nsegments:\n  - {length: 0.18, width: 0.02}\n"
        "  - {length: 0.16, width: 0.02, x: 0.18, y: -0.08, angle: 90}\n")


def test_a_users_own_tool_gets_its_pb_and_success_in_the_report(store, tmp_path):
    env2 = copied_store(store, tmp_path)
    (tmp_path / "mytools" / "tool").mkdir(parents=True)
    (tmp_path / "mytools" / "tool" / "rake.yaml").write_text(RAKE)
    # the README's command for a tool of one's own, on the reproduction's seed and scale
    out = tba(tmp_path, env2, "stage=evaluate", "tool=rake", "eval.tools=[rake]", "eval.goals_per_tool=3",
              "eval.methods=[plan,none]", f"hydra.searchpath=[file://{tmp_path / 'mytools'}]", *TINY, f"seed={SEEDS[0]}")
    assert out.returncode == 0, out.stderr[-3000:]
    assert re.search(r"^rake\s", out.stdout, re.M), out.stdout[-2000:]  # its row in the printed summary
    done = tba(tmp_path, env2, "stage=report", "report.name=own", f"report.root={tmp_path / 'reports'}")
    assert done.returncode == 0, done.stderr[-3000:]
    folder = tmp_path / "reports" / "own"
    table = pd.read_csv(folder / "own_tools.csv")
    assert list(table.tool) == ["rake"] and int(table.seed.iloc[0]) == SEEDS[0] and int(table.goals.iloc[0]) == 3
    client = mlflow.MlflowClient(env2["MLFLOW_TRACKING_URI"])
    metrics = tracking.run_metrics(client, table["run id"].iloc[0])
    assert metrics["eval.success.rake.r4"] == pytest.approx(table["success r4"].iloc[0])
    assert table.PB.iloc[0].startswith("(") and 0 <= table["worst shipped unseen r4"].iloc[0] <= 1
    assert "## Tools of your own" in (folder / "README.md").read_text()
