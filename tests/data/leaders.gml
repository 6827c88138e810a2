graph [
  directed 1
  node [ id 0 label "x" leader 1 ]
  node [ id 1 label "y" leader 0 ]
  node [ id 2 label "z" leader 1 ]
  edge [ source 0 target 1 ]
  edge [ source 2 target 1 ]
  edge [ source 1 target 0 ]
]
