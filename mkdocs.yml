site_name: flight-harness
site_description: Fly linear-model multi-aircraft planners around JSBSim 6-DOF aircraft over a real MAVLink link, and report whether separation held and which assumption broke.
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Tutorial:
      - First run: tutorial/first-run.md
      - Reading a report: tutorial/report.md
      - Writing a scenario: tutorial/scenario.md
      - An own planner: tutorial/planner.md
      - An own airframe: tutorial/airframe.md
      - A campaign: tutorial/campaign.md
      - Falsification: falsification.md
  - Concepts:
      - The guarantee: concepts/guarantee.md
      - The audit: concepts/audit.md
      - The two worlds: concepts/worlds.md
      - The MAVLink link: concepts/link.md
      - Ground stations: ground-stations.md
      - Long routes: concepts/routes.md
      - Simultaneous arrival: concepts/arrival.md
      - Campaigns in depth: concepts/campaigns.md
  - Reference:
      - Commands at a glance: usage.md
      - Command line: reference/cli.md
      - Scenario file: reference/scenario.md
      - Planner options: reference/planner_options.md
      - Campaign file: reference/campaign.md
      - Airframe profile: reference/profile.md
      - Run directory and report.json: reference/run-directory.md
      - report.json keys: reference/report.md
      - The recording: reference/recording.md
  - Results: results.md
  - Performance: performance.md
  - Design decisions: decisions.md
  - Mutation testing: mutation.md
  - Contributing: contributing.md
  - Changelog: changelog.md
