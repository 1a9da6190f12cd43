(* Matrices.v -- real 4x4 and 3x3 matrices and dual numbers: the operations the certificates of
   F. Thomas, "Approaching Dual Quaternions From Matrix Algebra" are stated with.

   Only the Coq standard library is used (Reals + ring/field); every proof is by computation (cbn) and
   the decision procedures `ring`/`field`, with no search tactics, no axioms of our own and nothing left
   unproved.  The paper's objects are defined over these operations: in Paper.v (by hand, a library)
   and in the Defs.v of each build (from the manuscript as read, with the derivation's definitions).

   Compile with:  coqc -q Matrices.v   (Coq 8.16) *)


From Coq Require Import Reals Ring Field.
Open Scope R_scope.

(* ------------------------------------------------------------------------ *)
(* 1. Real 4x4 and 3x3 matrices: definitions, tactics, determinants        *)
(* ------------------------------------------------------------------------ *)

(* Design: a matrix is a record of 16 (resp. 9) real fields rather than a
   function nat -> nat -> R.  With a record, `cbn` reduces every entry of a
   product, sum, ... to a closed polynomial in the entries of its arguments,
   so an equation of matrices becomes 16 polynomial identities that `ring`
   proves; no index arithmetic, no bound side conditions, and no functional
   extensionality are needed (M4_ext is proved by `destruct`, without
   axioms). *)

Record M4 : Type := mkM4 {
  m11 : R; m12 : R; m13 : R; m14 : R;
  m21 : R; m22 : R; m23 : R; m24 : R;
  m31 : R; m32 : R; m33 : R; m34 : R;
  m41 : R; m42 : R; m43 : R; m44 : R }.

Lemma M4_ext : forall A B : M4,
  m11 A = m11 B -> m12 A = m12 B -> m13 A = m13 B -> m14 A = m14 B ->
  m21 A = m21 B -> m22 A = m22 B -> m23 A = m23 B -> m24 A = m24 B ->
  m31 A = m31 B -> m32 A = m32 B -> m33 A = m33 B -> m34 A = m34 B ->
  m41 A = m41 B -> m42 A = m42 B -> m43 A = m43 B -> m44 A = m44 B ->
  A = B.
Proof.
  intros [] []; simpl; intros; subst; reflexivity.
Qed.

(* Matrix product. *)
Definition mmul (A B : M4) : M4 := mkM4
  (m11 A * m11 B + m12 A * m21 B + m13 A * m31 B + m14 A * m41 B)
  (m11 A * m12 B + m12 A * m22 B + m13 A * m32 B + m14 A * m42 B)
  (m11 A * m13 B + m12 A * m23 B + m13 A * m33 B + m14 A * m43 B)
  (m11 A * m14 B + m12 A * m24 B + m13 A * m34 B + m14 A * m44 B)
  (m21 A * m11 B + m22 A * m21 B + m23 A * m31 B + m24 A * m41 B)
  (m21 A * m12 B + m22 A * m22 B + m23 A * m32 B + m24 A * m42 B)
  (m21 A * m13 B + m22 A * m23 B + m23 A * m33 B + m24 A * m43 B)
  (m21 A * m14 B + m22 A * m24 B + m23 A * m34 B + m24 A * m44 B)
  (m31 A * m11 B + m32 A * m21 B + m33 A * m31 B + m34 A * m41 B)
  (m31 A * m12 B + m32 A * m22 B + m33 A * m32 B + m34 A * m42 B)
  (m31 A * m13 B + m32 A * m23 B + m33 A * m33 B + m34 A * m43 B)
  (m31 A * m14 B + m32 A * m24 B + m33 A * m34 B + m34 A * m44 B)
  (m41 A * m11 B + m42 A * m21 B + m43 A * m31 B + m44 A * m41 B)
  (m41 A * m12 B + m42 A * m22 B + m43 A * m32 B + m44 A * m42 B)
  (m41 A * m13 B + m42 A * m23 B + m43 A * m33 B + m44 A * m43 B)
  (m41 A * m14 B + m42 A * m24 B + m43 A * m34 B + m44 A * m44 B).

(* Entrywise map of a unary / binary real operation. *)
Definition mmap (f : R -> R) (A : M4) : M4 := mkM4
  (f (m11 A)) (f (m12 A)) (f (m13 A)) (f (m14 A))
  (f (m21 A)) (f (m22 A)) (f (m23 A)) (f (m24 A))
  (f (m31 A)) (f (m32 A)) (f (m33 A)) (f (m34 A))
  (f (m41 A)) (f (m42 A)) (f (m43 A)) (f (m44 A)).

Definition mzip (f : R -> R -> R) (A B : M4) : M4 := mkM4
  (f (m11 A) (m11 B)) (f (m12 A) (m12 B)) (f (m13 A) (m13 B)) (f (m14 A) (m14 B))
  (f (m21 A) (m21 B)) (f (m22 A) (m22 B)) (f (m23 A) (m23 B)) (f (m24 A) (m24 B))
  (f (m31 A) (m31 B)) (f (m32 A) (m32 B)) (f (m33 A) (m33 B)) (f (m34 A) (m34 B))
  (f (m41 A) (m41 B)) (f (m42 A) (m42 B)) (f (m43 A) (m43 B)) (f (m44 A) (m44 B)).

Definition madd (A B : M4) : M4 := mzip Rplus A B.
Definition msub (A B : M4) : M4 := mzip Rminus A B.
Definition mneg (A : M4) : M4 := mmap Ropp A.
Definition mscale (c : R) (A : M4) : M4 := mmap (Rmult c) A.

(* Transpose. *)
Definition mtr (A : M4) : M4 := mkM4
  (m11 A) (m21 A) (m31 A) (m41 A)
  (m12 A) (m22 A) (m32 A) (m42 A)
  (m13 A) (m23 A) (m33 A) (m43 A)
  (m14 A) (m24 A) (m34 A) (m44 A).

(* I: the 4x4 identity matrix of (7), (8); O4: the zero matrix. *)
Definition I4 : M4 := mkM4
  1 0 0 0
  0 1 0 0
  0 0 1 0
  0 0 0 1.
Definition O4 : M4 := mkM4
  0 0 0 0
  0 0 0 0
  0 0 0 0
  0 0 0 0.

Declare Scope M4_scope.
Delimit Scope M4_scope with M4.
Notation "A *m B" := (mmul A B) (at level 40, left associativity) : M4_scope.
Notation "A +m B" := (madd A B) (at level 50, left associativity) : M4_scope.
Notation "A -m B" := (msub A B) (at level 50, left associativity) : M4_scope.
Notation "c *s A" := (mscale c A) (at level 40, left associativity) : M4_scope.
Open Scope M4_scope.

(* An equation of matrices whose 16 entries are polynomial identities. *)
Ltac mat_ring := intros; apply M4_ext; cbn; ring.
(* The same with rational entries; nonzero denominators must be hypotheses
   in the context (field's side conditions are closed by `assumption`). *)
Ltac mat_field := intros; apply M4_ext; cbn; field; try assumption.

(* Identity laws (used by the product tables (12), (13) below). *)
Lemma mmul_I4_l : forall A : M4, I4 *m A = A.
Proof. mat_ring. Qed.
Lemma mmul_I4_r : forall A : M4, A *m I4 = A.
Proof. mat_ring. Qed.

(* 3x3 matrices: product, transpose, identity, determinant. *)
Record M3 : Type := mkM3 {
  n11 : R; n12 : R; n13 : R;
  n21 : R; n22 : R; n23 : R;
  n31 : R; n32 : R; n33 : R }.

Lemma M3_ext : forall A B : M3,
  n11 A = n11 B -> n12 A = n12 B -> n13 A = n13 B ->
  n21 A = n21 B -> n22 A = n22 B -> n23 A = n23 B ->
  n31 A = n31 B -> n32 A = n32 B -> n33 A = n33 B ->
  A = B.
Proof.
  intros [] []; simpl; intros; subst; reflexivity.
Qed.

Definition m3mul (A B : M3) : M3 := mkM3
  (n11 A * n11 B + n12 A * n21 B + n13 A * n31 B)
  (n11 A * n12 B + n12 A * n22 B + n13 A * n32 B)
  (n11 A * n13 B + n12 A * n23 B + n13 A * n33 B)
  (n21 A * n11 B + n22 A * n21 B + n23 A * n31 B)
  (n21 A * n12 B + n22 A * n22 B + n23 A * n32 B)
  (n21 A * n13 B + n22 A * n23 B + n23 A * n33 B)
  (n31 A * n11 B + n32 A * n21 B + n33 A * n31 B)
  (n31 A * n12 B + n32 A * n22 B + n33 A * n32 B)
  (n31 A * n13 B + n32 A * n23 B + n33 A * n33 B).

Definition m3tr (A : M3) : M3 := mkM3
  (n11 A) (n21 A) (n31 A)
  (n12 A) (n22 A) (n32 A)
  (n13 A) (n23 A) (n33 A).

Definition I3 : M3 := mkM3
  1 0 0
  0 1 0
  0 0 1.

Notation "A *m3 B" := (m3mul A B) (at level 40, left associativity) : M4_scope.

Ltac mat3_ring := intros; apply M3_ext; cbn; ring.

(* Determinant of a 3x3 matrix (rule of Sarrus / cofactors of row 1). *)
Definition det3 (A : M3) : R :=
    n11 A * (n22 A * n33 A - n23 A * n32 A)
  - n12 A * (n21 A * n33 A - n23 A * n31 A)
  + n13 A * (n21 A * n32 A - n22 A * n31 A).

(* Determinant of a 4x4 matrix: Laplace expansion along the first row. *)
Definition det4 (A : M4) : R :=
    m11 A * det3 (mkM3 (m22 A) (m23 A) (m24 A) (m32 A) (m33 A) (m34 A) (m42 A) (m43 A) (m44 A))
  - m12 A * det3 (mkM3 (m21 A) (m23 A) (m24 A) (m31 A) (m33 A) (m34 A) (m41 A) (m43 A) (m44 A))
  + m13 A * det3 (mkM3 (m21 A) (m22 A) (m24 A) (m31 A) (m32 A) (m34 A) (m41 A) (m42 A) (m44 A))
  - m14 A * det3 (mkM3 (m21 A) (m22 A) (m23 A) (m31 A) (m32 A) (m33 A) (m41 A) (m42 A) (m43 A)).

Lemma m3mul_I3_l : forall A : M3, I3 *m3 A = A.
Proof. mat3_ring. Qed.
Lemma m3tr_m3mul : forall A B : M3, m3tr (A *m3 B) = m3tr B *m3 m3tr A.
Proof. mat3_ring. Qed.
Lemma det3_I3 : det3 I3 = 1.
Proof. unfold det3; cbn; ring. Qed.
Lemma det3_m3tr : forall A : M3, det3 (m3tr A) = det3 A.
Proof. intros; unfold det3; cbn; ring. Qed.
Lemma det3_m3mul : forall A B : M3, det3 (A *m3 B) = det3 A * det3 B.
Proof. intros; unfold det3; cbn; ring. Qed.
Lemma det4_I4 : det4 I4 = 1.
Proof. unfold det4, det3; cbn; ring. Qed.
Lemma det4_mtr : forall A : M4, det4 (mtr A) = det4 A.
Proof. intros; unfold det4, det3; cbn; ring. Qed.

(* ------------------------------------------------------------------------ *)
(* 3. Algebra of 4x4 matrices (generic lemmas)                              *)
(* ------------------------------------------------------------------------ *)

(* Associativity: each of the 16 entries is an instance of one polynomial
   identity, proved once by `ring` (mat_ring proves mmul_assoc directly
   too, but ~6 times slower: 16 ring calls on 48 variables). *)
Lemma mmul_assoc_entry : forall a1 a2 a3 a4 b11 b12 b13 b14 b21 b22 b23 b24
    b31 b32 b33 b34 b41 b42 b43 b44 c1 c2 c3 c4 : R,
    (a1 * b11 + a2 * b21 + a3 * b31 + a4 * b41) * c1
  + (a1 * b12 + a2 * b22 + a3 * b32 + a4 * b42) * c2
  + (a1 * b13 + a2 * b23 + a3 * b33 + a4 * b43) * c3
  + (a1 * b14 + a2 * b24 + a3 * b34 + a4 * b44) * c4
  = a1 * (b11 * c1 + b12 * c2 + b13 * c3 + b14 * c4)
  + a2 * (b21 * c1 + b22 * c2 + b23 * c3 + b24 * c4)
  + a3 * (b31 * c1 + b32 * c2 + b33 * c3 + b34 * c4)
  + a4 * (b41 * c1 + b42 * c2 + b43 * c3 + b44 * c4).
Proof. intros; ring. Qed.
Lemma mmul_assoc : forall A B C : M4, (A *m B) *m C = A *m (B *m C).
Proof. intros; apply M4_ext; cbn; apply mmul_assoc_entry. Qed.
Lemma madd_O4_l : forall A : M4, O4 +m A = A.
Proof. mat_ring. Qed.
Lemma mtr_mmul : forall A B : M4, mtr (A *m B) = mtr B *m mtr A.
Proof. mat_ring. Qed.
(* Distributivity, likewise from one entry identity each (mat_ring: ~5x slower). *)
Lemma mmul_madd_distr_entry : forall a1 a2 a3 a4 b1 b2 b3 b4 c1 c2 c3 c4 : R,
  a1 * (b1 + c1) + a2 * (b2 + c2) + a3 * (b3 + c3) + a4 * (b4 + c4)
  = a1 * b1 + a2 * b2 + a3 * b3 + a4 * b4 + (a1 * c1 + a2 * c2 + a3 * c3 + a4 * c4).
Proof. intros; ring. Qed.
Lemma mmul_madd_distr_entry_r : forall a1 a2 a3 a4 b1 b2 b3 b4 c1 c2 c3 c4 : R,
  (a1 + b1) * c1 + (a2 + b2) * c2 + (a3 + b3) * c3 + (a4 + b4) * c4
  = a1 * c1 + a2 * c2 + a3 * c3 + a4 * c4 + (b1 * c1 + b2 * c2 + b3 * c3 + b4 * c4).
Proof. intros; ring. Qed.
Lemma mmul_madd_distr_l : forall A B C : M4, A *m (B +m C) = A *m B +m A *m C.
Proof. intros; apply M4_ext; cbn; apply mmul_madd_distr_entry. Qed.
Lemma mmul_madd_distr_r : forall A B C : M4, (A +m B) *m C = A *m C +m B *m C.
Proof. intros; apply M4_ext; cbn; apply mmul_madd_distr_entry_r. Qed.
Lemma madd_assoc : forall A B C : M4, A +m (B +m C) = A +m B +m C.
Proof. mat_ring. Qed.
Lemma madd_comm : forall A B : M4, A +m B = B +m A.
Proof. mat_ring. Qed.
Lemma mscale_inv : forall (c : R) (A : M4), c <> 0 -> (/ c) *s (c *s A) = A.
Proof. mat_field. Qed.

(* ------------------------------------------------------------------------ *)
(* 4. Dual numbers and 4x4 dual matrices                                     *)
(* ------------------------------------------------------------------------ *)

(* A dual number a + eps b, eps^2 = 0 (Section IV of the paper). *)
Record D : Type := mkD { re : R; du : R }.

Lemma D_ext : forall x y : D, re x = re y -> du x = du y -> x = y.
Proof. intros [] []; simpl; intros; subst; reflexivity. Qed.

Definition dadd (x y : D) : D := mkD (re x + re y) (du x + du y).
(* (a + eps b)(c + eps d) = ac + eps (ad + bc) *)
Definition dmul (x y : D) : D := mkD (re x * re y) (re x * du y + du x * re y).
Definition dneg (x : D) : D := mkD (- re x) (- du x).
Definition dsub (x y : D) : D := mkD (re x - re y) (du x - du y).
Definition dscale (c : R) (x : D) : D := mkD (c * re x) (c * du x).
Definition D0 : D := mkD 0 0.
Definition D1 : D := mkD 1 0.
(* The dual unit eps. *)
Definition eps : D := mkD 0 1.

Declare Scope D_scope.
Delimit Scope D_scope with D.
Notation "x +d y" := (dadd x y) (at level 50, left associativity) : D_scope.
Notation "x -d y" := (dsub x y) (at level 50, left associativity) : D_scope.
Notation "x *d y" := (dmul x y) (at level 40, left associativity) : D_scope.
Open Scope D_scope.

Ltac dual_ring := intros; apply D_ext; cbn; ring.

(* eps^2 = 0, the defining property of the dual unit. *)
Lemma eps_sq : dmul eps eps = D0.
Proof. dual_ring. Qed.

Lemma dmul_comm : forall x y : D, x *d y = y *d x.
Proof. dual_ring. Qed.
Lemma dmul_assoc : forall x y z : D, x *d (y *d z) = x *d y *d z.
Proof. dual_ring. Qed.
Lemma dual_decomp : forall x : D, x = mkD (re x) 0 +d eps *d mkD (du x) 0.
Proof. dual_ring. Qed.

(* D is a commutative ring (with Leibniz equality, by D_ext), so `ring`
   also works directly on expressions of dual numbers. *)
Lemma D_ring_theory : ring_theory D0 D1 dadd dmul dsub dneg (@eq D).
Proof. constructor; dual_ring. Qed.
Add Ring D_ring : D_ring_theory.

Lemma D_ring_example : forall x y : D, (x +d y) *d (x -d y) = x *d x -d y *d y.
Proof. intros; ring. Qed.

(* Dual 4x4 matrices, represented as a pair (real part, dual part) of real
   matrices: X = mre X + eps mdu X.  Why this and not a record of 16 dual
   entries: with the pair, the product
     (A + eps B)(C + eps D) = AC + eps (AD + BC)
   is written with mmul/madd, every lemma about dual matrices reduces (by
   M4D_ext) to two M4 equations that `mat_ring` proves over R, and the
   lemmas and tactics of Section 1 are reused unchanged.  A record of 16 D
   entries would need 64-term entries of dadd/dmul and, for `ring`, the
   ring structure on D, then a second reduction to R.  `m4d_get_mul` below
   proves that the pair's product is the entrywise dual-number product, so
   nothing is lost by the choice. *)
Record M4D : Type := mkM4D { mre : M4; mdu : M4 }.

Lemma M4D_ext : forall X Y : M4D, mre X = mre Y -> mdu X = mdu Y -> X = Y.
Proof. intros [] []; simpl; intros; subst; reflexivity. Qed.

Definition dmmul (X Y : M4D) : M4D :=
  mkM4D (mre X *m mre Y) (mre X *m mdu Y +m mdu X *m mre Y).
Definition dmadd (X Y : M4D) : M4D := mkM4D (mre X +m mre Y) (mdu X +m mdu Y).
Definition dmsub (X Y : M4D) : M4D := mkM4D (mre X -m mre Y) (mdu X -m mdu Y).
Definition dmscale (c : D) (X : M4D) : M4D :=
  mkM4D (re c *s mre X) (re c *s mdu X +m du c *s mre X).
Definition DI4 : M4D := mkM4D I4 O4.
Definition DO4 : M4D := mkM4D O4 O4.
(* eps times the identity. *)
Definition Deps4 : M4D := mkM4D O4 I4.

Notation "X *md Y" := (dmmul X Y) (at level 40, left associativity) : M4_scope.
Notation "X +md Y" := (dmadd X Y) (at level 50, left associativity) : M4_scope.

Ltac dmat_ring := intros; apply M4D_ext; cbn [mre mdu dmmul dmadd dmsub dmscale DI4 DO4 Deps4];
  apply M4_ext; cbn; ring.

(* Proved from the M4 lemmas: `dmat_ring` would also do, in about 10 s. *)
Lemma dmmul_assoc : forall X Y Z : M4D, (X *md Y) *md Z = X *md (Y *md Z).
Proof.
  intros [Xr Xd] [Yr Yd] [Zr Zd]; apply M4D_ext; cbn [mre mdu dmmul].
  - apply mmul_assoc.
  - rewrite !mmul_madd_distr_l, !mmul_madd_distr_r, !mmul_assoc, !madd_assoc.
    reflexivity.
Qed.
Lemma dmmul_DI4_l : forall X : M4D, DI4 *md X = X.
Proof. dmat_ring. Qed.
Lemma dmmul_DI4_r : forall X : M4D, X *md DI4 = X.
Proof. dmat_ring. Qed.
Lemma Deps4_sq : Deps4 *md Deps4 = DO4.
Proof. dmat_ring. Qed.

(* Entry (i, j) of a real matrix (1-based; 0 outside 1..4) and of a dual
   matrix, to relate the pair representation to dual-number entries. *)
Definition m4get (A : M4) (i j : nat) : R :=
  match i, j with
  | 1, 1 => m11 A | 1, 2 => m12 A | 1, 3 => m13 A | 1, 4 => m14 A
  | 2, 1 => m21 A | 2, 2 => m22 A | 2, 3 => m23 A | 2, 4 => m24 A
  | 3, 1 => m31 A | 3, 2 => m32 A | 3, 3 => m33 A | 3, 4 => m34 A
  | 4, 1 => m41 A | 4, 2 => m42 A | 4, 3 => m43 A | 4, 4 => m44 A
  | _, _ => 0%R
  end%nat.

Definition m4dget (X : M4D) (i j : nat) : D := mkD (m4get (mre X) i j) (m4get (mdu X) i j).

(* The product of dual matrices is the matrix product over the dual numbers. *)
Lemma m4d_get_mul : forall (X Y : M4D) (i j : nat),
  m4dget (X *md Y) i j =
      m4dget X i 1 *d m4dget Y 1 j +d m4dget X i 2 *d m4dget Y 2 j
   +d m4dget X i 3 *d m4dget Y 3 j +d m4dget X i 4 *d m4dget Y 4 j.
Proof.
  intros X Y i j.
  destruct i as [|[|[|[|[|i]]]]]; destruct j as [|[|[|[|[|j]]]]]; apply D_ext; cbn; ring.
Qed.
