output:
  summary: run-summary.json
  render_every: 25
