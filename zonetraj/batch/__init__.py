"""Cell-design studies at scale: a study file (``STUDY.toml``) of arm variants × motions ×
modes, each task planned, timed and replayed as in :mod:`zonetraj.study`, run in this process
or on a Dask cluster, stored per task so a killed study resumes, and reported across variants.
Writing the report: :mod:`zonetraj.batch.outputs` (imports matplotlib)."""

from zonetraj._core.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "zonetraj.batch.report": ("VariantSummary", "summarize_variants"),
    "zonetraj.batch.runner": ("BatchRun", "run_batch"),
    "zonetraj.batch.spec": ("PARAMETERS", "MotionSpec", "StudySpec", "Variant", "read_study"),
    "zonetraj.batch.store": ("TaskStore",),
    "zonetraj.batch.tasks": ("Task", "execute_task", "make_tasks", "study_columns"),
    "zonetraj.batch.variants": ("PreparedVariant", "prepare_variant", "prepared_before", "variant_model"),
})
