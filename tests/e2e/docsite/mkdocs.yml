# The documentation site of the embedding e2e test (tests/e2e/docsite.test.mjs):
# MkDocs with the Material theme and its instant (client-side) navigation.
# The test copies this folder, puts the two origins in place of @DOCS@ and
# @CALC@, and builds it with `mkdocs build`.
site_name: Track notes
site_url: "@DOCS@/"
use_directory_urls: true
theme:
  name: material
  # No web fonts: a site with a strict CSP loads nothing from a third origin.
  font: false
  features:
    - navigation.instant
nav:
  - Welds: index.md
  - Speeds: speeds.md
plugins:
  - search
# The custom element, loaded once from the calculator's origin, as a classic
# script (the default here, and Docusaurus's `scripts` entries too).
extra_javascript:
  - "@CALC@/www/wheelrail-calculator.js"
