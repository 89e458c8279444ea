# Contributors: `pip install pre-commit && pre-commit install` runs these on every commit
# (`pre-commit run --all-files` on the whole tree). Ruff and mypy read their settings from
# pyproject.toml; CI runs the same checks through the test suite.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.8
    hooks:
      - id: ruff-check
      - id: ruff-format
  - repo: https://github.com/pre-commit/mirrors-mypy
    rev: v2.5.0
    hooks:
      - id: mypy
        files: ^src/
        args: [src/castorlab]
        pass_filenames: false
        additional_dependencies: ["numpy>=1.26"]
