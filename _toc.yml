# Table of contents: chapters numbered like the report's sections
format: jb-book
root: book/intro
parts:
  - caption: The report
    numbered: true
    chapters:
      - file: book/ch1_gravimeter
      - file: book/ch2_analytical_model
      - file: book/ch3_planar_stiffness
      - file: book/ch4_spatial_stiffness
      - file: book/ch5_stewart_platform
  - caption: Beyond the report
    chapters:
      - file: book/three_strategies
      - file: book/measured_plant
      - file: book/actuator_placement
      - file: book/stewart_design
      - file: book/bad_input
      - file: book/api
