"""Markdown templates of the studies' notes (``<study>.md``), filled from each run's metrics
by :func:`puma_control.report.prose.render_notes`."""
