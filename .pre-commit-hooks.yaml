# pre-commit hooks provided by mulinex-gen (https://pre-commit.com).
# In a robot repository's .pre-commit-config.yaml:
#   - repo: <url of mulinex-gen>
#     rev: <tag>
#     hooks:
#       - id: mulinex-gen-check
- id: mulinex-gen-check
  name: mulinex-gen check (generated code matches the robot descriptions)
  description: >-
    Fails with a diff when generated/ is out of date for the robots whose files changed;
    fix it with `mulinex-gen generate`.
  entry: mulinex-gen check --changed-files
  language: python
  files: ^(robots|generated)/
  pass_filenames: true
  require_serial: true
