real: 0.5
integer: -3
count: 4
small: 2
id: 7
f: 1.5
flag: true
text: a
reals: [1, 2.5, -3]
names: [a, b]
xyz: [1, 2, 3]
q: [0, 1, 2, 3, 4, 5]
section: {real: 0.25, text: b}
items:
  - {count: 1}
  - {count: 8}
