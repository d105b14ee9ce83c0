"""The validation report: every case of the validation specification (S1..S11) run, compared and written up.

``python -m tether_ros.validation`` (``make report``) runs the scenarios headless into temporary bags,
compares what the bags hold with the published values of :mod:`tether_ros.validation.published`, draws
the figures in the style of the papers' and writes ``docs/validation/report.md`` beside them.
"""
