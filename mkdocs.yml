site_name: yolo-robot
site_description: YOLO, a creativity-stimulating toy robot — its mind, simulator and drivers
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
nav:
  - Home: index.md
  - Make your own character in 15 minutes: tutorial.md
  - Original scripts: original-scripts.md
  - New behaviour kinds: extending.md
  - Event hooks: hooks.md
  - Build and run the robot: robot.md
  - Running a study: study.md
  - A classroom of robots (hub): classroom.md
  - Session log schema: log-schema.md
  - Input files, limits and errors: files.md
  - API reference: api.md
  - Changes: changes.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            members_order: source
            heading_level: 3
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
