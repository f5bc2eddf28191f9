name: [unclosed
source: x
