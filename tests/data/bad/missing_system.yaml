vacts: 1
name: bad
