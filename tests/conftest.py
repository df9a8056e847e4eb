"""Shared pytest configuration: single-thread BLAS, the hypothesis profiles, shared helpers.

BLAS threads: the matrices here are small (tens of states). A threaded BLAS on a machine
with few cores only adds contention, enough to make timings of whole suites vary by a
factor of several. The environment variables are set before numpy is first imported (for
libraries loaded later in the session), and a session fixture limits the already loaded
libraries with threadpoolctl when it is installed.

The ``ci`` profile (loaded by default) is deterministic and bounded: a fixed number of
examples per property, derandomised generation (the same examples on every run, so a CI
failure reproduces locally), no example database written to the working tree, and no
per-example deadline: the properties are numerical, and their run time measures the
machine they share, not a slow path (speed is checked by the scripts in ``benchmarks/``).
``HYPOTHESIS_PROFILE=dev`` runs a wider, randomised search for local bug hunting.

Tests marked ``slow`` (registered in ``pyproject.toml``) are left out of the fast tier,
``pytest -m "not slow"``.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import warnings  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

# On a failure, hypothesis's pytest plugin imports its patch writer, which (through libcst)
# imports mypy_extensions and triggers a DeprecationWarning; under `filterwarnings = error`
# that turns a readable falsifying example into an INTERNALERROR. Import it once, quietly.
with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    try:
        import hypothesis.extra._patching  # noqa: F401
    except ImportError:  # pragma: no cover - optional dependency chain
        pass

settings.register_profile(
    "ci",
    max_examples=25,
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    # Vehicle strategies build several floats and filter geometry; data generation is not
    # what these suites test.
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile(
    "dev",
    max_examples=300,
    deadline=None,
    derandomize=False,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


# The slow tier, measured (`pytest --durations`): whole files that are slow as a whole
# (subprocess and signal tests, reports sharing an expensive fixture, notebooks, the built
# site), and test functions of several seconds each (every parameter of them, or the one
# named with its parameter). Kept here in one list rather than as decorators spread over
# the files; a test marked ``@pytest.mark.slow`` in its own file is slow too.
SLOW_FILES = frozenset({
    "tests/test_browser.py",
    "tests/test_notebooks.py",
    "tests/test_site_links.py",
    "tests/studies/test_report.py",
    "tests/studies/test_report_damper.py",
    "tests/studies/test_report_index.py",
    "tests/studies/test_sweep_resume.py",
})
SLOW_TESTS = {
    "tests/test_docs.py": {
        "test_code_block_runs",
        "test_docstring_examples[ayd_ss.lateral.describing_function]",
        "test_docstring_examples[ayd_ss.lateral.plots]",
        "test_docstring_examples[ayd_ss.studies.design_map]",
    },
    "tests/test_explore.py": {
        "test_a_speed_change_keeps_the_background",
        "test_a_vehicle_file_with_lateral_data",
        "test_an_update_moves_the_same_artists",
        "test_table_equals_nmv_after_moving_the_sliders",
        "test_the_critical_speed_does_not_hold_up_an_update",
        "test_track_and_index_selectors",
    },
    "tests/test_lazy_imports.py": {
        "test_every_module_imports_first_in_a_fresh_interpreter",
        "test_quick_commands_load_no_heavy_package",
    },
    "tests/cli/test_cli_accuracy.py": {
        "test_a_warning_reaches_the_user_as_one_line",
        "test_the_suggested_method_answers",
    },
    "tests/cli/test_cli_bad_input.py": {
        "test_interrupted_sweep_leaves_no_corrupt_output",
        "test_no_traceback_reaches_a_real_terminal",
    },
    "tests/cli/test_cli_comfort.py": {
        "test_index_choices_and_entry_point",
    },
    "tests/cli/test_cli_comfort_signal.py": {
        "test_a_time_column_in_seconds_is_checked_against_fs[elapsed [s]]",
        "test_a_time_column_in_seconds_is_checked_against_fs[timestamp_s]",
        "test_every_zone_with_times_headline_is_worst_and_spans_agree",
        "test_sinusoid_nmv_from_wab_magnitude[1.0]",
    },
    "tests/cli/test_cli_design_vehicle.py": {
        "test_design_file_with_lateral_table_only_keeps_the_reference_nmv",
        "test_design_refines_between_the_grid_neighbours",
        "test_design_takes_the_vertical_vehicle_from_the_file",
        "test_design_warns_when_the_optimum_is_on_the_edge",
    },
    "tests/cli/test_cli_index.py": {
        "test_signal_index_refuses_a_foreign_weighting",
        "test_signal_iso2631_of_a_sinusoid_is_the_table_weight",
        "test_signal_wz_of_a_sinusoid_is_sperlings_classical_value[10.0]",
        "test_signal_wz_of_a_sinusoid_is_sperlings_classical_value[5.0]",
        "test_simulate_index_option",
    },
    "tests/cli/test_cli_paths.py": {
        "test_our_own_finished_sweep_of_other_options_needs_force",
        "test_report_does_not_overwrite_a_foreign_file",
    },
    "tests/cli/test_cli_sweep.py": {
        "test_a_finished_sweep_of_other_options_is_not_replaced_without_force",
        "test_no_ayd_and_damper_forms",
        "test_psd_and_modal_options",
    },
    "tests/cli/test_cli_sweep_scheduler.py": {
        "test_bad_scheduler_address_fails_fast_in_one_line",
        "test_killed_cluster_sweep_resumes_with_only_the_rest",
        "test_sweep_on_a_cluster_equals_the_local_sweep",
    },
    "tests/cli/test_cli_vehicle.py": {
        "test_simulate",
    },
    "tests/cli/test_cli_vehicle_studies.py": {
        "test_every_track_option_takes_the_track_catalogue",
    },
    "tests/comfort/test_batched.py": {
        "test_broadcasting_and_threads",
        "test_user_page_examples_run",
    },
    "tests/comfort/test_batched_grid.py": {
        "test_stiff_laws_against_frequency_integration",
    },
    "tests/comfort/test_chain.py": {
        "test_bode_plot_works_on_the_chain_and_the_vehicle",
        "test_track_transfer_matches_exact_delays_in_band",
    },
    "tests/comfort/test_comfort.py": {
        "test_exact_agrees_with_frequency_integration",
    },
    "tests/comfort/test_edge_cases.py": {
        "test_low_speed_exact_equals_frequency_integration",
        "test_stiff_maxwell_agrees_with_frequency_and_dashpot[1000000000.0-10.0]",
        "test_very_low_speed_tends_to_the_uncorrelated_wheelset_limit",
    },
    "tests/comfort/test_equivalent_linear.py": {
        "test_sigma_v_is_the_dashpot_velocity_rms_and_a_fixed_point",
    },
    "tests/comfort/test_error_estimate.py": {
        "test_closed_form_estimate_bounds_the_real_error",
        "test_former_estimate_understated_the_error",
        "test_gramian_estimate_bounds_the_real_error",
        "test_ordinary_vehicle_is_unchanged_and_quiet",
        "test_result_above_the_tolerance_is_refused",
    },
    "tests/comfort/test_filter_cache.py": {
        "test_speed_batch_cache_is_bounded_in_bytes",
    },
    "tests/comfort/test_frequency_slow_poles.py": {
        "test_frequency_method_converges_where_the_exact_method_answers[kw1]",
        "test_frequency_method_converges_where_the_exact_method_answers[kw2]",
    },
    "tests/comfort/test_frequency_tail.py": {
        "test_frequency_agrees_with_exact_on_fast_light_modes",
        "test_frequency_agrees_with_resolved_grid_where_exact_is_refused",
    },
    "tests/comfort/test_indices.py": {
        "test_a_psd_table_is_refused_by_the_exact_method",
        "test_every_spectrum_exact_agrees_with_frequency",
        "test_fit_against_its_own_table_by_the_frequency_method",
        "test_new_weightings_exact_agrees_with_frequency",
    },
    "tests/comfort/test_pipeline.py": {
        "test_a_spectrum_with_a_pole_at_the_origin_by_frequency_and_rate_form",
        "test_exact_frequency_and_pade_agree[6 wheelsets-250.0]",
        "test_exact_frequency_and_pade_agree[6 wheelsets-60.0]",
        "test_simulation_is_keyed_by_points_and_shifts_by_the_description",
        "test_track_transfer_error_names_an_existing_option",
    },
    "tests/comfort/test_properties.py": {
        "test_exact_equals_frequency_integration",
        "test_passive_vehicle_is_strictly_stable",
        "test_residue_path_equals_gramian_expm_path",
    },
    "tests/comfort/test_psd.py": {
        "test_psd_integrates_to_the_exact_variance",
    },
    "tests/comfort/test_simulate.py": {
        "test_block_rms_and_cc_are_consistent",
        "test_frequency_integration_reproduces_h2_rms",
        "test_simulated_rms_agrees_with_h2_within_four_sd",
        "test_sinusoidal_track_gives_the_analog_amplitude_up_to_a_quarter_of_fs",
        "test_standard_nmv_follows_block_rms_scatter",
        "test_track_scaling_and_reproducibility",
    },
    "tests/comfort/test_simulate_index.py": {
        "test_index_nmv_is_the_default_result",
        "test_time_domain_index_agrees_with_h2_within_four_sd",
    },
    "tests/comfort/test_simulate_nonlinear.py": {
        "test_linear_law_reproduces_simulate_comfort_realisation",
        "test_step_is_converged_at_400_hz",
        "test_stepper_single_maxwell_against_fine_explicit_integration",
    },
    "tests/comfort/test_stiff_laws.py": {
        "test_stiff_law_agrees_with_frequency_integration_without_warning",
    },
    "tests/dampers/test_fit.py": {
        "test_standard_errors_are_calibrated_over_repeated_noise",
    },
    "tests/dampers/test_fit_edges.py": {
        "test_cli_fits_every_model_and_fix_option",
        "test_sample_works_after_a_non_editable_install",
        "test_undefined_standard_error_gives_strict_json_and_a_warning",
    },
    "tests/excitation/test_catalogue.py": {
        "test_csv_kinds",
    },
    "tests/excitation/test_delays.py": {
        "test_wheelset_chain_matches_exact_delays",
    },
    "tests/excitation/test_measured.py": {
        "test_fit_of_a_synthetic_profile_recovers_ore",
        "test_profile_csv",
    },
    "tests/excitation/test_tabulated.py": {
        "test_a_sharp_peak_is_fitted_without_spikes_between_the_points",
        "test_cli_shows_the_fit_error",
        "test_coverage_is_reported_and_a_mostly_uncovered_band_refused",
        "test_higher_order_spectrum_is_fitted_stable_and_minimum_phase",
        "test_peak_table_gives_the_variance_of_the_table_itself",
    },
    "tests/io/test_fuzz_csv.py": {
        "test_acceleration_reader_on_a_corrupted_valid_record",
        "test_acceleration_reader_on_arbitrary_bytes",
        "test_acceleration_reader_on_structured_csv",
        "test_damper_reader_on_structured_csv",
        "test_damper_reader_round_trips_valid_files",
    },
    "tests/io/test_logger_csv.py": {
        "test_mean_near_one_labelled_m_per_s2_warns",
        "test_utf16_with_bom_and_latin1_named_or_refused",
    },
    "tests/io/test_signals.py": {
        "test_every_column_in_seconds_is_a_time_base[Messzeit_sec]",
        "test_every_column_in_seconds_is_a_time_base[elapsed [s]]",
        "test_every_column_in_seconds_is_a_time_base[t (s)]",
        "test_every_column_in_seconds_is_a_time_base[time_seconds]",
        "test_every_column_in_seconds_is_a_time_base[timestamp_s]",
        "test_non_uniform_time_base_names_the_line",
        "test_time_column_gives_fs_and_samples",
        "test_without_a_time_column_the_errors_suggest_time_column",
    },
    "tests/io/test_vehicle_file_lateral.py": {
        "test_empty_vehicle_file_through_the_cli_has_no_traceback",
        "test_template_has_a_lateral_table_that_stability_and_design_use",
    },
    "tests/lateral/test_comfort_lateral.py": {
        "test_exact_variance_matches_frequency_integration_and_pade[120.0]",
    },
    "tests/lateral/test_describing_function.py": {
        "test_blow_off_makes_a_subcritical_branch",
        "test_perturbation_grows_above_and_decays_below_the_predicted_speed",
    },
    "tests/lateral/test_design_map.py": {
        "test_best_design_is_the_constrained_minimum",
        "test_design_cli_json",
        "test_map_entries_are_the_single_point_results",
        "test_plot_design_map",
    },
    "tests/model/test_extreme_dampers.py": {
        "test_cli_eig_of_a_rigid_maxwell_damper_is_the_dashpot",
        "test_cli_eig_refuses_a_carbody_mode_that_is_not_oscillatory",
        "test_cli_nmv_of_a_vanishing_damper_is_no_damper",
    },
    "tests/studies/test_design_optimum.py": {
        "test_k_and_c_jointly_is_a_kkt_point",
        "test_manchester_design_is_not_beaten_by_its_neighbours",
    },
    "tests/studies/test_report_blow_off.py": {
        "test_blow_off_files_are_in_the_manifest",
        "test_blow_off_numbers_equal_a_direct_call",
        "test_blow_off_section_is_in_both_pages_with_readable_headers",
        "test_layout_figure_is_near_the_top_with_a_caption",
        "test_layout_is_of_the_reports_own_vehicle",
    },
    "tests/studies/test_sweep.py": {
        "test_frequency_sweep_in_speed_blocks_equals_exact",
        "test_netcdf_round_trip_and_reuse",
        "test_psd_integrates_to_the_variance",
    },
    "tests/studies/test_sweep_dask.py": {
        "test_interrupted_dask_sweep_resumes_with_only_the_rest",
    },
    "tests/studies/test_sweep_indices.py": {
        "test_checkpoint_hash_includes_the_indices",
    },
    "tests/studies/test_sweep_store.py": {
        "test_compression_shrinks_the_file_and_changes_no_value",
        "test_save_and_load_of_an_in_memory_dataset",
        "test_streamed_file_equals_the_in_memory_sweep",
    },
    "tests/studies/test_threads.py": {
        "test_sweep_tasks_and_workers_use_one_blas_thread_without_environment_variables",
    },
    "tests/weighting/test_sperling.py": {
        "test_wz_of_a_sinusoid_matches_sperlings_classical_formula[10.0]",
        "test_wz_of_a_sinusoid_matches_sperlings_classical_formula[5.0]",
    },
}


COLLECTED: dict[str, set[str]] = {}
"""Every collected test by file, before the tiers deselect any (read by
tests/test_slow_list.py)."""


def pytest_collection_modifyitems(config, items):
    """Mark the slow tier (see :data:`SLOW_FILES` and :data:`SLOW_TESTS`)."""
    for item in items:
        try:
            path = item.path.relative_to(config.rootpath).as_posix()
        except ValueError:  # a test outside the repository
            continue
        name = getattr(item, "originalname", None) or item.name
        COLLECTED.setdefault(path, set()).update((name, item.name))
        slow = SLOW_TESTS.get(path, ())
        if path in SLOW_FILES or name in slow or item.name in slow:
            item.add_marker(pytest.mark.slow)
        if "drawn_report" in getattr(item, "fixturenames", ()):
            # one worker of `pytest -n 2 --dist loadgroup` builds the shared report once
            item.add_marker(pytest.mark.xdist_group("drawn_report"))


@pytest.fixture(scope="session", autouse=True)
def _single_thread_blas():
    """One BLAS/OpenMP thread for the whole session (see the module docstring)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # the environment variables above still apply
        yield
        return
    with threadpool_limits(limits=1):
        yield


def point_nmv(vehicle, speed_kmh: float = 300.0,
              points=("center", "front", "rear")) -> np.ndarray:
    """NMV_z of ``vehicle`` at ``speed_kmh`` at ``points``, by the default (exact) method."""
    from ayd_ss.comfort.model import ComfortModel

    res = ComfortModel(vehicle).nmv(speed_kmh)
    return np.array([getattr(res, p) for p in points])


def children_of(pid: int) -> set[int]:
    """Pids whose parent is ``pid`` (Linux /proc)."""
    out = set()
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] != "Z":
                out.add(int(d))
    return out
