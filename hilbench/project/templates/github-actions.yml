# A CI job for this hilbench project (GitHub Actions syntax; other CIs run the same lines).
# Copy it to .github/workflows/hil.yml of your repository, with PROJECT set to where the
# project lies in it (hilbench init wrote it there).
name: hil
on: [push, pull_request]
env:
  PROJECT: "{project}"
jobs:
  hil:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with: {python-version: "3.11"}
      - run: pip install hilbench   # or the wheel you test with, and your own package
      - run: hilbench validate "$PROJECT/cases"
      - run: hilbench run "$PROJECT/cases" -n 2 --out reports/this --junitxml reports/junit.xml
      - uses: actions/upload-artifact@v4
        if: always()
        with: {name: hil-report, path: reports/}
