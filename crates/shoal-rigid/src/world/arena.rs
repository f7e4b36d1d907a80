//! A slot arena with a LIFO free list: handles are indices, freed slots are reused most
//! recently freed first, so the same sequence of operations always yields the same handles.

pub(crate) struct Arena<T> {
    slots: Vec<Option<T>>,
    free: Vec<u32>,
    len: usize,
}

impl<T> Default for Arena<T> {
    fn default() -> Self {
        Arena {
            slots: Vec::new(),
            free: Vec::new(),
            len: 0,
        }
    }
}

impl<T> Arena<T> {
    pub fn insert(&mut self, value: T) -> u32 {
        self.len += 1;
        if let Some(i) = self.free.pop() {
            self.slots[i as usize] = Some(value);
            i
        } else {
            self.slots.push(Some(value));
            (self.slots.len() - 1) as u32
        }
    }

    pub fn remove(&mut self, i: u32) -> Option<T> {
        let v = self.slots.get_mut(i as usize)?.take()?;
        self.free.push(i);
        self.len -= 1;
        Some(v)
    }

    #[inline]
    pub fn get(&self, i: u32) -> Option<&T> {
        self.slots.get(i as usize)?.as_ref()
    }

    #[inline]
    pub fn get_mut(&mut self, i: u32) -> Option<&mut T> {
        self.slots.get_mut(i as usize)?.as_mut()
    }

    pub fn len(&self) -> usize {
        self.len
    }
}

impl<T> std::ops::Index<u32> for Arena<T> {
    type Output = T;
    /// Internal access to a handle already known to be live.
    #[inline]
    fn index(&self, i: u32) -> &T {
        self.slots[i as usize].as_ref().expect("dead arena slot")
    }
}

impl<T> std::ops::IndexMut<u32> for Arena<T> {
    #[inline]
    fn index_mut(&mut self, i: u32) -> &mut T {
        self.slots[i as usize].as_mut().expect("dead arena slot")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reuses_freed_slots_lifo() {
        let mut a = Arena::default();
        let x = a.insert(1);
        let y = a.insert(2);
        let _z = a.insert(3);
        a.remove(x);
        a.remove(y);
        assert_eq!(a.len(), 1);
        assert_eq!(a.insert(4), y);
        assert_eq!(a.insert(5), x);
        assert!(a.get(7).is_none());
        assert_eq!(a[x], 5);
    }
}
