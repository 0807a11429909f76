"""The comparison the paper's comparative claims are judged on: ``fjdsc compare``'s cost timing."""

from __future__ import annotations

from fjdsc.config import load_experiment


def test_a_diverged_law_is_run_once_in_the_cost_timing(monkeypatch, tmp_path):
    """compare times a law's run on a second run, except a law that diverged: its only run is its cost."""
    import fjdsc.compare.run as compare_module

    real_run, runs, first = compare_module.run, [], {}

    def run(setup, *args, **kwargs):
        result, metrics = real_run(setup, *args, **kwargs)
        runs.append(setup.experiment.name)
        first.setdefault(setup.experiment.name, result)
        if setup.experiment.name.endswith("pd_gravity"):  # as if it had left its bounds
            result.diverged, result.message = True, "state left |x| <= 10000 at t=0.2 s"
        return result, metrics

    monkeypatch.setattr(compare_module, "run", run)
    exp = load_experiment("paper/baseline", {"simulation": {"duration": 0.2}})
    got = compare_module.compare(exp, ["pd_gravity", "singular_perturbation"], tmp_path / "out", plots=False)
    assert runs.count("baseline_pd_gravity") == 1
    assert runs.count("baseline_singular_perturbation") == 2  # a run that finishes is timed on a second one
    diverged = got.rows[0]
    assert diverged.status == "diverged"
    assert diverged.run_cpu_s == first["baseline_pd_gravity"].stats.cpu_time_s
