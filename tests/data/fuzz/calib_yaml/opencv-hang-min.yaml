%YAML:1.
  s:7
ncv-
]